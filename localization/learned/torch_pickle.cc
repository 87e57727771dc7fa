#include "localization/learned/torch_pickle.h"

#include <caffe2/serialize/inline_container.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <deque>
#include <fstream>
#include <functional>
#include <iterator>
#include <memory>
#include <optional>
#include <string_view>
#include <system_error>
#include <unordered_map>
#include <utility>
#include <vector>

#include "localization/learned/tensor_file.h"
#include "robot/util/atomic_file.h"
#include "robot/util/input_error.h"

namespace vtrb::localization::learned {
namespace {

// A hostile data.pkl could grow the stack by one value per byte; torch.save's pickles hold at most
// a few thousand values on it (the pickler writes dict items in batches of 1000).
constexpr size_t kMaxStack = size_t{1} << 20;
constexpr size_t kMaxDimensions = 64;

/// The little-endian unsigned integer of `width` bytes at `at` (the caller checks the bounds).
uint64_t LittleEndian(std::string_view bytes, size_t at, int width) {
  uint64_t value = 0;
  for (int i = width - 1; i >= 0; --i) value = value << 8 | static_cast<uint8_t>(bytes[at + i]);
  return value;
}

// ---------------------------------------------------------------------------------------------
// The zip archive

/// A central directory entry's uncompressed size, read as miniz (LibTorch's zip reader) reads it:
/// the 32-bit field, or the zip64 extra field's when that says 0xffffffff (UINT64_MAX when the
/// extra field is missing).
uint64_t EntrySize(std::string_view zip, size_t entry, size_t name_size, size_t extra_size) {
  const uint64_t size = LittleEndian(zip, entry + 24, 4);
  if (size != 0xffffffff) return size;
  for (size_t at = entry + 46 + name_size, end = at + extra_size; end - at >= 4;) {
    const uint64_t id = LittleEndian(zip, at, 2);
    const size_t field = LittleEndian(zip, at + 2, 2);
    if (end - at - 4 < field) break;
    if (id == 1 && field >= 8) return LittleEndian(zip, at + 4, 8);
    at += 4 + field;
  }
  return UINT64_MAX;
}

/// Where the central directory starts and how many entries it has, found as miniz finds them: the
/// last end record, or the zip64 end record that its locator points at. False without an end
/// record.
bool CentralDirectory(std::string_view zip, uint64_t& offset, uint64_t& entries) {
  if (zip.size() < 22) return false;
  size_t end = zip.size() - 22;
  while (LittleEndian(zip, end, 4) != 0x06054b50) {
    if (end == 0 || zip.size() - end >= 22 + 0xffff) return false;
    --end;
  }
  offset = LittleEndian(zip, end + 16, 4);
  entries = LittleEndian(zip, end + 10, 2);
  if (end >= 20 + 56 && LittleEndian(zip, end - 20, 4) == 0x07064b50) {
    const uint64_t end64 = LittleEndian(zip, end - 12, 8);
    if (end64 > zip.size() - 56) return false;
    if (LittleEndian(zip, end64, 4) == 0x06064b50) {
      entries = LittleEndian(zip, end64 + 32, 8);
      offset = LittleEndian(zip, end64 + 48, 8);
    }
  }
  return true;
}

/// Throws unless `bytes` start like a torch.save zip archive and every record claims at most as
/// many bytes as the file has: LibTorch's reader allocates a record's claimed size before reading
/// it, and torch.save stores records uncompressed, so a larger claim is a corrupt or hostile file.
void CheckZip(std::string_view bytes, const std::string& name) {
  if (!bytes.empty() && static_cast<uint8_t>(bytes[0]) == 0x80) {
    throw InputError(name +
                     ": legacy torch.save format: load and re-save it with torch.save(obj, path) "
                     "in torch >= 1.6");
  }
  uint64_t at = 0;
  uint64_t entries = 0;
  if (bytes.substr(0, 4) != std::string_view("PK\3\4", 4) ||
      !CentralDirectory(bytes, at, entries)) {
    throw InputError(name + ": not a torch.save file (not a zip archive, or truncated)");
  }
  for (uint64_t i = 0; i < entries; ++i) {
    if (at > bytes.size() || bytes.size() - at < 46 || LittleEndian(bytes, at, 4) != 0x02014b50) {
      throw InputError(name + ": corrupt zip archive (central directory)");
    }
    const size_t name_size = LittleEndian(bytes, at + 28, 2);
    const size_t extra_size = LittleEndian(bytes, at + 30, 2);
    const size_t comment_size = LittleEndian(bytes, at + 32, 2);
    if (bytes.size() - at - 46 < name_size + extra_size + comment_size) {
      throw InputError(name + ": corrupt zip archive (central directory)");
    }
    const uint64_t size = EntrySize(bytes, at, name_size, extra_size);
    if (size > bytes.size()) {
      throw InputError(name + ": corrupt zip archive: record '" +
                       std::string(bytes.substr(at + 46, std::min<size_t>(name_size, 80))) +
                       "' claims more bytes than the file has");
    }
    at += 46 + name_size + extra_size + comment_size;
  }
}

/// LibTorch's zip reader over bytes in memory. Reads past the end come back short, which the reader
/// reports (its own MemoryReadAdapter would read out of bounds).
class BytesReadAdapter final : public caffe2::serialize::ReadAdapterInterface {
 public:
  explicit BytesReadAdapter(std::string_view bytes) : bytes_(bytes) {}
  size_t size() const override { return bytes_.size(); }
  size_t read(uint64_t pos, void* buf, size_t n, const char* /*what*/) const override {
    if (pos >= bytes_.size()) return 0;
    n = std::min<uint64_t>(n, bytes_.size() - pos);
    if (n > 0) std::memcpy(buf, bytes_.data() + pos, n);
    return n;
  }

 private:
  std::string_view bytes_;
};

/// Throws when the archive's byteorder record (torch >= 2.1 writes one) is not "little".
void CheckByteOrder(caffe2::serialize::PyTorchStreamReader& reader, const std::string& name) {
  if (!reader.hasRecord("byteorder")) return;
  const auto [data, size] = reader.getRecord("byteorder");
  const std::string_view order(static_cast<const char*>(data.get()), size);
  if (order == "little") return;
  if (order == "big") {
    throw InputError(name +
                     ": written on a big-endian machine (byteorder 'big'); only "
                     "little-endian files are supported");
  }
  throw InputError(name + ": unknown byteorder '" + std::string(order.substr(0, 16)) + "'");
}

/// The storage record data/<key> as a 1-D tensor of `numel` elements of `dtype`.
torch::Tensor ReadStorage(caffe2::serialize::PyTorchStreamReader& reader, const std::string& key,
                          c10::ScalarType dtype, int64_t numel, const std::string& name) {
  const std::string record = "data/" + key;
  if (!reader.hasRecord(record)) {
    throw InputError(name + ": storage record '" + record + "' is missing");
  }
  const auto [data, size] = reader.getRecord(record);
  const size_t element = c10::elementSize(dtype);
  if (static_cast<uint64_t>(numel) > size / element) {
    throw InputError(name + ": storage record '" + record + "' has " + std::to_string(size) +
                     " bytes, too few for " + std::to_string(numel) + " " + c10::toString(dtype) +
                     " elements");
  }
  // Bytes other than 0 and 1 are no valid bools: bool storages are read as bytes, then compared.
  const c10::ScalarType stored = dtype == c10::kBool ? c10::kByte : dtype;
  torch::Tensor storage = torch::empty({numel}, torch::TensorOptions().dtype(stored));
  if (numel > 0) std::memcpy(storage.data_ptr(), data.get(), numel * element);
  return dtype == c10::kBool ? storage.ne(0) : storage;
}

/// The dtype of a storage class named by a persistent id; none for classes this reader lacks.
std::optional<c10::ScalarType> StorageDtype(std::string_view storage_class) {
  static constexpr std::pair<std::string_view, c10::ScalarType> kDtypes[] = {
      {"torch.FloatStorage", c10::kFloat}, {"torch.DoubleStorage", c10::kDouble},
      {"torch.HalfStorage", c10::kHalf},   {"torch.BFloat16Storage", c10::kBFloat16},
      {"torch.LongStorage", c10::kLong},   {"torch.IntStorage", c10::kInt},
      {"torch.ShortStorage", c10::kShort}, {"torch.CharStorage", c10::kChar},
      {"torch.ByteStorage", c10::kByte},   {"torch.BoolStorage", c10::kBool}};
  for (const auto& [known, dtype] : kDtypes) {
    if (storage_class == known) return dtype;
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// The pickle machine

struct Sequence;
struct Dict;

/// One Python value. Lists, tuples and dicts point into the Unpickler that made them, which owns
/// them all: memo references share them as in Python, and cycles (a list that holds itself) and
/// deep nesting cost no leak and no recursion when they are freed.
struct Value {
  enum class Kind {
    kNone,
    kBool,
    kInt,
    kFloat,
    kStr,
    kBytes,
    kList,
    kTuple,
    kDict,
    kGlobal,
    kObject,
    kStorage,
    kTensor
  };
  Kind kind = Kind::kNone;
  int64_t number = 0;                       // bool, int
  double real = 0;                          // float
  std::shared_ptr<const std::string> text;  // str, bytes; a global's or an object's "module.name"
  Sequence* sequence = nullptr;             // list, tuple (and sets, kept as lists)
  Dict* dict = nullptr;                     // dict, OrderedDict
  torch::Tensor tensor;                     // a storage (1-D, the whole record) or a tensor
};

struct Sequence {
  std::vector<Value> items;
};

/// Items in insertion order; keys of any type (nothing here looks one up but by str).
struct Dict {
  std::vector<std::pair<Value, Value>> items;
};

/// What `value` is, for messages.
std::string KindName(const Value& value) {
  static constexpr const char* kNames[] = {"None",   "bool",    "int",   "float", "str",
                                           "bytes",  "list",    "tuple", "dict",  "global",
                                           "object", "storage", "tensor"};
  const std::string kind = kNames[static_cast<int>(value.kind)];
  if (value.kind == Value::Kind::kGlobal || value.kind == Value::Kind::kObject) {
    return kind + " " + value.text->substr(0, 80);
  }
  return kind;
}

bool IsStr(const Value& value, std::string_view text) {
  return value.kind == Value::Kind::kStr && *value.text == text;
}

/// Runs a pickle (protocols 2 to 5, as torch.save and numpy write them) without running Python:
/// tensors are rebuilt from their storages, every other class's instance is an opaque object.
class Unpickler {
 public:
  /// Returns the storage `key` as a 1-D tensor of `numel` elements of `dtype`, or throws.
  using LoadStorage =
      std::function<torch::Tensor(const std::string& key, c10::ScalarType dtype, int64_t numel)>;

  /// `copy_budget`: the most bytes the tensors may copy out of their storages in all (a storage
  /// is copied once per tensor that views it, and a pickle can view one storage many times).
  Unpickler(std::string_view pickle, std::string name, LoadStorage load_storage,
            int64_t copy_budget)
      : pickle_(pickle),
        name_(std::move(name)),
        load_storage_(std::move(load_storage)),
        copy_budget_(copy_budget) {}

  /// The object the pickle builds, valid while this Unpickler lives.
  Value Run() {
    while (true) {
      op_position_ = position_;
      if (position_ == pickle_.size()) Fail("truncated: the pickle ends without STOP");
      const auto op = static_cast<uint8_t>(pickle_[position_++]);
      if (op == '.') return Pop();  // STOP
      if (!(ScalarOp(op) || TextOp(op) || StackOp(op) || ContainerOp(op) || ObjectOp(op))) {
        char code[48];
        std::snprintf(code, sizeof(code), "unknown or unsupported opcode 0x%02x", op);
        Fail(code);
      }
    }
  }

 private:
  using Kind = Value::Kind;

  [[noreturn]] void Fail(const std::string& what) const {
    throw InputError(name_ + ": data.pkl byte " + std::to_string(op_position_) + ": " + what);
  }

  // Reading the pickle.
  std::string_view Take(uint64_t size) {
    if (size > pickle_.size() - position_) {
      Fail("truncated: needs " + std::to_string(size) + " more bytes, " +
           std::to_string(pickle_.size() - position_) + " left");
    }
    position_ += size;
    return pickle_.substr(position_ - size, size);
  }
  uint64_t Unsigned(int width) { return LittleEndian(Take(width), 0, width); }
  std::string_view Line() {
    const size_t end = pickle_.find('\n', position_);
    if (end == std::string_view::npos) Fail("truncated: a line without its end");
    const size_t length = end - position_;
    return Take(length + 1).substr(0, length);
  }

  // The stack: values above the last mark are reachable, as in CPython.
  size_t Fence() const { return marks_.empty() ? 0 : marks_.back(); }
  void Push(Value value) {
    if (stack_.size() >= kMaxStack) Fail("more than " + std::to_string(kMaxStack) + " values");
    stack_.push_back(std::move(value));
  }
  Value Pop() {
    if (stack_.size() <= Fence()) Fail("stack underflow");
    Value value = std::move(stack_.back());
    stack_.pop_back();
    return value;
  }
  Value& Top() {
    if (stack_.size() <= Fence()) Fail("stack underflow");
    return stack_.back();
  }
  std::vector<Value> PopToMark() {
    if (marks_.empty()) Fail("no MARK to pop to");
    const auto mark = static_cast<std::ptrdiff_t>(marks_.back());
    marks_.pop_back();
    std::vector<Value> items(std::make_move_iterator(stack_.begin() + mark),
                             std::make_move_iterator(stack_.end()));
    stack_.erase(stack_.begin() + mark, stack_.end());
    return items;
  }

  // New values.
  Value NewSequence(Kind kind, std::vector<Value> items) {
    Value value;
    value.kind = kind;
    value.sequence = &sequences_.emplace_back(Sequence{std::move(items)});
    return value;
  }
  Value NewDict() {
    Value value;
    value.kind = Kind::kDict;
    value.dict = &dicts_.emplace_back();
    return value;
  }
  Value NewText(Kind kind, std::string_view text) {
    Value value;
    value.kind = kind;
    value.text = std::make_shared<const std::string>(text);
    return value;
  }
  static Value Int(int64_t number) {
    Value value;
    value.kind = Kind::kInt;
    value.number = number;
    return value;
  }

  /// LONG1 and LONG4: a two's-complement little-endian integer of `size` bytes, at most 8.
  int64_t Long(uint64_t size) {
    if (size > 8) Fail("an integer of " + std::to_string(size) + " bytes (more than 64 bits)");
    const std::string_view bytes = Take(size);
    uint64_t value = LittleEndian(bytes, 0, static_cast<int>(size));
    if (size > 0 && size < 8 && (static_cast<uint8_t>(bytes[size - 1]) & 0x80)) {
      value |= ~uint64_t{0} << (8 * size);
    }
    return static_cast<int64_t>(value);
  }

  bool ScalarOp(uint8_t op) {
    Value value;
    switch (op) {
      case 'N':  // NONE
        break;
      case 0x88:  // NEWTRUE
      case 0x89:  // NEWFALSE
        value.kind = Kind::kBool;
        value.number = op == 0x88;
        break;
      case 'J':  // BININT
        value = Int(static_cast<int32_t>(Unsigned(4)));
        break;
      case 'K':  // BININT1
        value = Int(static_cast<int64_t>(Unsigned(1)));
        break;
      case 'M':  // BININT2
        value = Int(static_cast<int64_t>(Unsigned(2)));
        break;
      case 0x8a:  // LONG1
        value = Int(Long(Unsigned(1)));
        break;
      case 0x8b:  // LONG4
        value = Int(Long(Unsigned(4)));
        break;
      case 'G': {  // BINFLOAT: a big-endian double
        const std::string_view bytes = Take(8);
        uint64_t bits = 0;
        for (const char byte : bytes) bits = bits << 8 | static_cast<uint8_t>(byte);
        value.kind = Kind::kFloat;
        std::memcpy(&value.real, &bits, sizeof(bits));
        break;
      }
      default:
        return false;
    }
    Push(std::move(value));
    return true;
  }

  bool TextOp(uint8_t op) {
    // Python 2 strings (BINSTRING, SHORT_BINSTRING) read as str, as Python 3 reads them.
    constexpr struct {
      uint8_t op;
      Kind kind;
      int width;  // of the length
    } kTextOps[] = {{'X', Kind::kStr, 4},   {0x8c, Kind::kStr, 1},   {0x8d, Kind::kStr, 8},
                    {'T', Kind::kStr, 4},   {'U', Kind::kStr, 1},    {'B', Kind::kBytes, 4},
                    {'C', Kind::kBytes, 1}, {0x8e, Kind::kBytes, 8}, {0x96, Kind::kBytes, 8}};
    for (const auto& text_op : kTextOps) {
      if (text_op.op != op) continue;
      const uint64_t size = Unsigned(text_op.width);
      Push(NewText(text_op.kind, Take(size)));
      return true;
    }
    return false;
  }

  bool StackOp(uint8_t op) {
    switch (op) {
      case '(':  // MARK
        if (marks_.size() >= kMaxStack) Fail("more than " + std::to_string(kMaxStack) + " marks");
        marks_.push_back(stack_.size());
        return true;
      case '0':  // POP: the top value, or the mark when the stack is at it (as CPython)
        if (!marks_.empty() && marks_.back() == stack_.size()) {
          marks_.pop_back();
        } else {
          Pop();
        }
        return true;
      case '1':  // POP_MARK
        PopToMark();
        return true;
      case '2': {  // DUP
        Value top = Top();
        Push(std::move(top));
        return true;
      }
      case 'q':     // BINPUT
      case 'r':     // LONG_BINPUT
      case 0x94: {  // MEMOIZE: at the memo's size
        const uint64_t index = op == 0x94 ? memo_.size() : Unsigned(op == 'q' ? 1 : 4);
        memo_[index] = Top();
        return true;
      }
      case 'h':    // BINGET
      case 'j': {  // LONG_BINGET
        const uint64_t index = Unsigned(op == 'h' ? 1 : 4);
        const auto found = memo_.find(index);
        if (found == memo_.end()) Fail("memo index " + std::to_string(index) + " was never set");
        Push(found->second);
        return true;
      }
      case 0x80:  // PROTO
        if (const uint64_t protocol = Unsigned(1); protocol > 5) {
          Fail("pickle protocol " + std::to_string(protocol) + " (this reader knows 2 to 5)");
        }
        return true;
      case 0x95:  // FRAME: only a hint to buffer reads; its length must fit
        if (Unsigned(8) > pickle_.size() - position_) Fail("truncated: a FRAME past the end");
        return true;
      default:
        return false;
    }
  }

  bool ContainerOp(uint8_t op) {
    switch (op) {
      case ']':   // EMPTY_LIST
      case 0x8f:  // EMPTY_SET
        Push(NewSequence(Kind::kList, {}));
        return true;
      case ')':  // EMPTY_TUPLE
        Push(NewSequence(Kind::kTuple, {}));
        return true;
      case '}':  // EMPTY_DICT
        Push(NewDict());
        return true;
      case 'l':   // LIST
      case 0x91:  // FROZENSET
        Push(NewSequence(Kind::kList, PopToMark()));
        return true;
      case 't':  // TUPLE
        Push(NewSequence(Kind::kTuple, PopToMark()));
        return true;
      case 0x85:    // TUPLE1
      case 0x86:    // TUPLE2
      case 0x87: {  // TUPLE3
        std::vector<Value> items(op - 0x84);
        for (auto item = items.rbegin(); item != items.rend(); ++item) *item = Pop();
        Push(NewSequence(Kind::kTuple, std::move(items)));
        return true;
      }
      case 'd': {  // DICT
        std::vector<Value> items = PopToMark();
        Push(NewDict());
        AddItems(std::move(items), /*pairs=*/true);
        return true;
      }
      case 'a': {  // APPEND
        std::vector<Value> items;
        items.push_back(Pop());
        AddItems(std::move(items), /*pairs=*/false);
        return true;
      }
      case 'e':   // APPENDS
      case 0x90:  // ADDITEMS
        AddItems(PopToMark(), /*pairs=*/false);
        return true;
      case 's': {  // SETITEM
        std::vector<Value> items(2);
        items[1] = Pop();
        items[0] = Pop();
        AddItems(std::move(items), /*pairs=*/true);
        return true;
      }
      case 'u':  // SETITEMS
        AddItems(PopToMark(), /*pairs=*/true);
        return true;
      default:
        return false;
    }
  }

  /// Adds `items` (keys and values when `pairs`) to the list or dict on top of the stack.
  void AddItems(std::vector<Value> items, bool pairs) {
    Value& target = Top();
    if (pairs && items.size() % 2 != 0) Fail("a key without its value");
    if (pairs && target.kind == Kind::kDict) {
      for (size_t i = 0; i < items.size(); i += 2) {
        target.dict->items.emplace_back(std::move(items[i]), std::move(items[i + 1]));
      }
    } else if (!pairs && target.kind == Kind::kList) {
      auto& list = target.sequence->items;
      list.insert(list.end(), std::make_move_iterator(items.begin()),
                  std::make_move_iterator(items.end()));
    } else if (target.kind != Kind::kObject) {
      // Instances of Python classes (subclasses of list or dict) take items, dropped with them.
      Fail(std::string(pairs ? "dict items" : "list items") + " for a " + KindName(target));
    }
  }

  bool ObjectOp(uint8_t op) {
    switch (op) {
      case 'c': {  // GLOBAL: module and name on a line each
        const std::string module(Line());
        Push(NewText(Kind::kGlobal, module + "." + std::string(Line())));
        return true;
      }
      case 0x93: {  // STACK_GLOBAL
        const Value name = Pop();
        const Value module = Pop();
        if (module.kind != Kind::kStr || name.kind != Kind::kStr) {
          Fail("STACK_GLOBAL of a " + KindName(module) + " and a " + KindName(name));
        }
        Push(NewText(Kind::kGlobal, *module.text + "." + *name.text));
        return true;
      }
      case 'R':     // REDUCE: callable(*args)
      case 0x81:    // NEWOBJ: cls.__new__(cls, *args)
      case 0x92: {  // NEWOBJ_EX: the same with keyword arguments, ignored
        if (op == 0x92) Pop();
        const Value args = Pop();
        const Value callable = Pop();
        Push(Call(callable, args));
        return true;
      }
      case 'b':  // BUILD: the state of objects and OrderedDicts is not needed
        Pop();
        Top();
        return true;
      case 'Q': {  // BINPERSID
        const Value id = Pop();
        Push(PersistentLoad(id));
        return true;
      }
      default:
        return false;
    }
  }

  /// What calling the global `callable` with `args` makes: tensors, dicts for OrderedDicts, the
  /// value of a type tag, and an opaque object of the class for anything else (numpy arrays and
  /// scalars, Python classes).
  Value Call(const Value& callable, const Value& args) {
    if (callable.kind != Kind::kGlobal) Fail("a call of a " + KindName(callable));
    const std::string& function = *callable.text;
    if (args.kind != Kind::kTuple) Fail(function + " called with a " + KindName(args));
    const std::vector<Value>& items = args.sequence->items;
    if (function == "torch._utils._rebuild_tensor_v2") return RebuildTensor(items);
    if (function == "torch._utils._rebuild_parameter" ||
        function == "torch._utils._rebuild_parameter_with_state") {
      if (items.empty() || items[0].kind != Kind::kTensor) Fail(function + " without a tensor");
      return items[0];
    }
    if (function == "collections.OrderedDict") return NewDict();
    // LibTorch's pickler (torch::pickle_save) tags typed containers: (the container, its type).
    if (function == "torch.jit._pickle.restore_type_tag") {
      if (items.empty()) Fail(function + " without a value");
      return items[0];
    }
    Value object;
    object.kind = Kind::kObject;
    object.text = callable.text;
    return object;
  }

  /// A tuple of non-negative ints (a size or a stride).
  std::vector<int64_t> Dimensions(const Value& value, const char* what) {
    if (value.kind != Kind::kTuple)
      Fail(std::string("a tensor's ") + what + " is a " + KindName(value));
    if (value.sequence->items.size() > kMaxDimensions) {
      Fail(std::string("a tensor's ") + what + " has more than " + std::to_string(kMaxDimensions) +
           " dimensions");
    }
    std::vector<int64_t> dimensions;
    for (const Value& item : value.sequence->items) {
      if (item.kind != Kind::kInt || item.number < 0) {
        Fail(std::string("a tensor's ") + what + " holds a negative value or a " + KindName(item));
      }
      dimensions.push_back(item.number);
    }
    return dimensions;
  }

  /// _rebuild_tensor_v2(storage, offset, size, stride, requires_grad, hooks[, metadata]): a copy
  /// of the view, after checking that it stays inside its storage.
  Value RebuildTensor(const std::vector<Value>& args) {
    if (args.size() < 4 || args[0].kind != Kind::kStorage || args[1].kind != Kind::kInt) {
      Fail("_rebuild_tensor_v2 without (storage, offset, size, stride, ...)");
    }
    const std::vector<int64_t> size = Dimensions(args[2], "size");
    const std::vector<int64_t> stride = Dimensions(args[3], "stride");
    if (size.size() != stride.size()) Fail("a tensor's size and stride differ in length");
    const torch::Tensor& storage = args[0].tensor;
    const int64_t offset = args[1].number;
    // Elements, and the last storage element the view reaches.
    int64_t count = 1;
    int64_t last = offset;
    for (size_t i = 0; i < size.size(); ++i) {
      int64_t reach = 0;
      if (__builtin_mul_overflow(count, size[i], &count) ||
          (size[i] > 0 && (__builtin_mul_overflow(size[i] - 1, stride[i], &reach) ||
                           __builtin_add_overflow(last, reach, &last)))) {
        Fail("a tensor's size and stride overflow 64 bits");
      }
    }
    if (offset < 0 || (count > 0 ? last >= storage.numel() : offset > storage.numel())) {
      Fail("a tensor reaches storage element " + std::to_string(last) + ", its storage has " +
           std::to_string(storage.numel()));
    }
    if (count > storage.numel()) {
      Fail("a tensor of " + std::to_string(count) + " elements repeats elements of its storage");
    }
    copied_bytes_ += count * static_cast<int64_t>(storage.element_size());
    if (copied_bytes_ > copy_budget_) {
      Fail("its tensors copy more than " + std::to_string(copy_budget_) +
           " bytes out of their storages (4 times the file's size: views repeated many times)");
    }
    Value tensor;
    tensor.kind = Kind::kTensor;
    tensor.tensor = storage.as_strided(size, stride, offset).clone();
    return tensor;
  }

  /// ('storage', storage class, key, location, numel): the storage, read once per key.
  Value PersistentLoad(const Value& id) {
    const bool shaped = id.kind == Kind::kTuple && id.sequence->items.size() == 5;
    const std::vector<Value>* items = shaped ? &id.sequence->items : nullptr;
    if (!shaped || !IsStr((*items)[0], "storage") || (*items)[1].kind != Kind::kGlobal ||
        (*items)[2].kind != Kind::kStr || (*items)[4].kind != Kind::kInt ||
        (*items)[4].number < 0) {
      Fail("a persistent id that is not ('storage', class, key, location, size)");
    }
    const std::string& storage_class = *(*items)[1].text;
    const std::optional<c10::ScalarType> dtype = StorageDtype(storage_class);
    if (!dtype) Fail("unsupported storage " + storage_class.substr(0, 80));
    Value storage;
    storage.kind = Kind::kStorage;
    storage.tensor = load_storage_(*(*items)[2].text, *dtype, (*items)[4].number);
    return storage;
  }

  std::string_view pickle_;
  size_t position_ = 0;
  size_t op_position_ = 0;  // where the opcode being run starts, for messages
  std::string name_;
  LoadStorage load_storage_;
  int64_t copy_budget_;
  int64_t copied_bytes_ = 0;
  std::vector<Value> stack_;
  std::vector<size_t> marks_;  // stack sizes at each MARK
  std::unordered_map<uint64_t, Value> memo_;
  std::deque<Sequence> sequences_;  // every list and tuple, at stable addresses
  std::deque<Dict> dicts_;
};

// ---------------------------------------------------------------------------------------------
// The state dict

/// At most 8 of the dict's keys, for messages.
std::string Keys(const Dict& dict) {
  std::string keys;
  for (size_t i = 0; i < dict.items.size() && i < 8; ++i) {
    const Value& key = dict.items[i].first;
    keys += (i > 0 ? ", " : "") +
            (key.kind == Value::Kind::kStr ? "'" + key.text->substr(0, 40) + "'" : KindName(key));
  }
  if (dict.items.size() > 8) keys += " and " + std::to_string(dict.items.size() - 8) + " more";
  return keys.empty() ? "none" : keys;
}

/// The str keys and tensor values of `dict`; throws on any other key or value, or none.
std::map<std::string, torch::Tensor> Tensors(const Dict& dict, const std::string& what) {
  std::map<std::string, torch::Tensor> tensors;
  for (const auto& [key, value] : dict.items) {
    if (key.kind != Value::Kind::kStr)
      throw InputError(what + " has a key that is a " + KindName(key));
    if (value.kind != Value::Kind::kTensor) {
      throw InputError(what + ": entry '" + key.text->substr(0, 80) + "' is a " + KindName(value) +
                       ", not a tensor");
    }
    tensors.insert_or_assign(*key.text, value.tensor);  // a later key wins, as in Python
  }
  if (tensors.empty()) throw InputError(what + " holds no tensors");
  return tensors;
}

/// The state dict that `top`, the file's object, is or holds under "model_state_dict".
std::map<std::string, torch::Tensor> StateDict(const Value& top, const std::string& name) {
  if (top.kind != Value::Kind::kDict) {
    throw InputError(name + ": holds a " + KindName(top) +
                     ", not a dict (a state dict, or a checkpoint with 'model_state_dict')");
  }
  const auto& items = top.dict->items;
  for (auto item = items.rbegin(); item != items.rend(); ++item) {
    if (!IsStr(item->first, "model_state_dict")) continue;
    if (item->second.kind != Value::Kind::kDict) {
      throw InputError(name + ": 'model_state_dict' is a " + KindName(item->second) +
                       ", not a dict");
    }
    return Tensors(*item->second.dict, name + ": 'model_state_dict'");
  }
  const bool all_tensors = std::all_of(items.begin(), items.end(), [](const auto& item) {
    return item.second.kind == Value::Kind::kTensor;
  });
  if (items.empty() || !all_tensors) {
    throw InputError(name +
                     ": a dict that is neither a state dict (tensors only) nor a checkpoint (with "
                     "'model_state_dict'); its keys: " +
                     Keys(*top.dict));
  }
  return Tensors(*top.dict, name);
}

}  // namespace

std::map<std::string, torch::Tensor> ReadTorchStateDict(const std::filesystem::path& path) {
  const std::string name = "torch file '" + path.string() + "'";
  const std::string bytes = ReadFileBytes(path, name);
  CheckZip(bytes, name);
  try {
    caffe2::serialize::PyTorchStreamReader reader(std::make_shared<BytesReadAdapter>(bytes));
    CheckByteOrder(reader, name);
    if (!reader.hasRecord("data.pkl")) throw InputError(name + ": no data.pkl record");
    const auto [pickle, pickle_size] = reader.getRecord("data.pkl");

    // Storages by key: tensors that shared one in Python share its record here.
    std::map<std::string, torch::Tensor> storages;
    auto load_storage = [&](const std::string& key, c10::ScalarType dtype, int64_t numel) {
      auto found = storages.find(key);
      if (found == storages.end()) {
        found = storages.emplace(key, ReadStorage(reader, key, dtype, numel, name)).first;
      }
      if (found->second.scalar_type() != dtype || found->second.numel() != numel) {
        throw InputError(name + ": storage '" + key + "' named with two dtypes or sizes");
      }
      return found->second;
    };
    Unpickler unpickler(std::string_view(static_cast<const char*>(pickle.get()), pickle_size), name,
                        load_storage, 4 * static_cast<int64_t>(bytes.size()) + (1 << 20));
    return StateDict(unpickler.Run(), name);
  } catch (const c10::Error& error) {
    throw InputError(name + ": " + error.what_without_backtrace());
  }
}

bool IsTorchSaveFile(const std::filesystem::path& path) {
  try {
    const std::string name = "torch file '" + path.string() + "'";
    const std::string bytes = ReadFileBytes(path, name);
    if (!bytes.empty() && static_cast<unsigned char>(bytes[0]) == 0x80) return true;  // PROTO
    CheckZip(bytes, name);
    caffe2::serialize::PyTorchStreamReader reader(std::make_shared<BytesReadAdapter>(bytes));
    return reader.hasRecord("data.pkl") && !reader.hasRecord("constants.pkl");
  } catch (const InputError&) {
    return false;
  } catch (const c10::Error&) {
    return false;
  }
}

}  // namespace vtrb::localization::learned
