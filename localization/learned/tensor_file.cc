#include "localization/learned/tensor_file.h"

#include <cstdint>
#include <cstring>
#include <optional>
#include <set>
#include <stdexcept>

#include "robot/util/fnv1a.h"
#include "robot/util/input_error.h"

namespace vtrb::localization::learned {
namespace {

// (C++17: the fuzz build compiles the LibTorch sources so.)
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "tensor files are little-endian; this build writes the host's bytes as they are");

constexpr std::string_view kMagic = "VTRBTNSR";
constexpr uint32_t kVersion = 1;
constexpr size_t kMaxName = 1024;
constexpr int kMaxDimensions = 8;

/// The format's code of a dtype, 0 for one it does not hold.
uint8_t DtypeCode(c10::ScalarType dtype) {
  switch (dtype) {
    case torch::kFloat32:
      return 1;
    case torch::kFloat16:
      return 2;
    case torch::kFloat64:
      return 3;
    case torch::kInt64:
      return 4;
    default:
      return 0;
  }
}

std::optional<c10::ScalarType> DtypeOf(uint8_t code) {
  switch (code) {
    case 1:
      return torch::kFloat32;
    case 2:
      return torch::kFloat16;
    case 3:
      return torch::kFloat64;
    case 4:
      return torch::kInt64;
    default:
      return std::nullopt;
  }
}

template <typename T>
void Append(std::string& out, T value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof value);
}

/// Reads the file's fields in order, each checked against the bytes left before the checksum.
class Reader {
 public:
  Reader(std::string_view bytes, const std::string& name) : bytes_(bytes), name_(name) {}

  template <typename T>
  T Read(const char* field) {
    T value;
    std::memcpy(&value, Take(sizeof value, field).data(), sizeof value);
    return value;
  }

  std::string_view Take(uint64_t size, const char* field) {
    if (size > bytes_.size() - at_) Fail(field, "truncated");
    const std::string_view taken = bytes_.substr(at_, size);
    at_ += size;
    return taken;
  }

  [[noreturn]] void Fail(const char* field, const std::string& what) const {
    throw InputError(name_ + ": byte offset " + std::to_string(at_) + " (" + field + "): " + what);
  }

  size_t offset() const { return at_; }
  size_t left() const { return bytes_.size() - at_; }

 private:
  std::string_view bytes_;
  const std::string& name_;
  size_t at_ = 0;
};

}  // namespace

std::string EncodeTensorFile(const NamedTensors& tensors) {
  std::string out(kMagic);
  Append(out, kVersion);
  Append(out, static_cast<uint32_t>(tensors.size()));
  std::set<std::string_view> names;
  for (const auto& [name, tensor] : tensors) {
    if (name.empty() || name.size() > kMaxName || name.find('\0') != std::string::npos) {
      throw std::invalid_argument("tensor file: the name '" + name +
                                  "' is empty, too long or has NUL");
    }
    if (!names.insert(name).second) {
      throw std::invalid_argument("tensor file: the name '" + name + "' is given twice");
    }
    const uint8_t code = DtypeCode(tensor.scalar_type());
    if (code == 0 || tensor.dim() > kMaxDimensions) {
      throw std::invalid_argument("tensor file: '" + name + "' has a dtype or rank it cannot hold");
    }
    Append(out, static_cast<uint16_t>(name.size()));
    out += name;
    Append(out, code);
    Append(out, static_cast<uint8_t>(tensor.dim()));
    for (const int64_t size : tensor.sizes()) Append(out, static_cast<uint64_t>(size));
    const torch::Tensor cpu = tensor.detach().to(torch::kCPU).contiguous();
    out.append(static_cast<const char*>(cpu.data_ptr()), cpu.numel() * cpu.element_size());
  }
  Append(out, Fnv1a64(out));
  return out;
}

bool IsTensorFile(std::string_view bytes) { return bytes.substr(0, kMagic.size()) == kMagic; }

std::map<std::string, torch::Tensor> DecodeTensorFile(std::string_view bytes,
                                                      const std::string& name) {
  if (!IsTensorFile(bytes)) throw InputError(name + ": not a vtrbench tensor file (no magic)");
  if (bytes.size() < kMagic.size() + 16) throw InputError(name + ": truncated");
  const size_t body = bytes.size() - 8;
  uint64_t checksum;
  std::memcpy(&checksum, bytes.data() + body, 8);
  if (Fnv1a64(bytes.substr(0, body)) != checksum) {
    throw InputError(name + ": checksum mismatch (a damaged or truncated file)");
  }

  Reader in(bytes.substr(0, body), name);
  in.Take(kMagic.size(), "magic");
  if (const auto version = in.Read<uint32_t>("format version"); version != kVersion) {
    in.Fail("format version",
            std::to_string(version) + ", this build reads " + std::to_string(kVersion));
  }
  const auto count = in.Read<uint32_t>("number of tensors");
  std::map<std::string, torch::Tensor> tensors;
  for (uint32_t i = 0; i < count; ++i) {
    const auto name_size = in.Read<uint16_t>("name length");
    if (name_size == 0 || name_size > kMaxName) in.Fail("name length", "outside [1, 1024]");
    const std::string tensor_name(in.Take(name_size, "name"));
    if (tensor_name.find('\0') != std::string::npos) in.Fail("name", "holds a NUL byte");
    const auto dtype = DtypeOf(in.Read<uint8_t>("dtype"));
    if (!dtype) in.Fail("dtype", "not 1 to 4");
    const auto dimensions = in.Read<uint8_t>("dimensions");
    if (dimensions > kMaxDimensions) in.Fail("dimensions", "over 8");
    std::vector<int64_t> sizes;
    // The product of the sizes other than 0 stays within 2^48 bytes (the elements are then checked
    // against the bytes left), so that neither it nor an empty tensor's strides can overflow.
    uint64_t extent = c10::elementSize(*dtype);
    bool empty = false;
    for (int d = 0; d < dimensions; ++d) {
      const auto size = in.Read<uint64_t>("dimension size");
      if (size == 0) {
        empty = true;
      } else if (extent > (uint64_t{1} << 48) / size) {
        in.Fail("dimension size", "over 2^48 bytes of elements");
      } else {
        extent *= size;
      }
      sizes.push_back(static_cast<int64_t>(size));
    }
    const uint64_t data_size = empty ? 0 : extent;
    const std::string_view data = in.Take(data_size, "elements");
    torch::Tensor tensor = torch::empty(sizes, torch::TensorOptions().dtype(*dtype));
    if (data_size > 0) std::memcpy(tensor.data_ptr(), data.data(), data_size);
    if (!tensors.emplace(tensor_name, std::move(tensor)).second) {
      in.Fail("name", "'" + tensor_name + "' given twice");
    }
  }
  if (in.left() != 0) in.Fail("end", std::to_string(in.left()) + " bytes after the last tensor");
  return tensors;
}

}  // namespace vtrb::localization::learned
