#include "localization/learned/torch_pickle.h"

#include <caffe2/serialize/inline_container.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <sstream>
#include <tuple>
#include <utility>
#include <vector>

#include "robot/util/input_error.h"
#include "tests/fresh_dir.h"

#ifndef VTRB_TEST_DATA_DIR
#error "VTRB_TEST_DATA_DIR must be defined as a string literal naming the tests/data directory"
#endif

namespace vtrb::localization::learned {
namespace {

namespace fs = std::filesystem;
using namespace std::string_literals;

const fs::path kFixtures = fs::path(VTRB_TEST_DATA_DIR) / "torch_pickle";

/// One line of expected.txt (tools/make_torch_pickle_fixtures.py): a tensor as Python read it.
struct ExpectedTensor {
  std::string name;
  std::string dtype;
  std::string shape;
  double sum = 0;
  double first = 0;
};

/// The lines of expected.txt about `file`, in the file's order.
std::vector<ExpectedTensor> ExpectedTensors(const std::string& file) {
  std::ifstream in(kFixtures / "expected.txt");
  std::vector<ExpectedTensor> tensors;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string line_file;
    ExpectedTensor tensor;
    std::string sum;
    std::string first;
    fields >> line_file >> tensor.name >> tensor.dtype >> tensor.shape >> sum >> first;
    tensor.sum = std::stod(sum);
    tensor.first = std::stod(first);
    if (line_file == file) tensors.push_back(tensor);
  }
  return tensors;
}

/// Python's name of a dtype (torch.float32 -> "float32").
std::string PythonDtype(c10::ScalarType dtype) {
  switch (dtype) {
    case c10::kFloat:
      return "float32";
    case c10::kHalf:
      return "float16";
    case c10::kDouble:
      return "float64";
    case c10::kLong:
      return "int64";
    default:
      return c10::toString(dtype);
  }
}

/// A shape as expected.txt writes it: [4,3,3,3], [] for a scalar.
std::string Shape(const torch::Tensor& tensor) {
  std::string shape = "[";
  for (int64_t i = 0; i < tensor.dim(); ++i) {
    shape += (i > 0 ? "," : "") + std::to_string(tensor.size(i));
  }
  return shape + "]";
}

/// Checks that `file`'s tensors are those of expected.txt: names, dtypes, shapes and values.
void ExpectTensorsAsInPython(const std::string& file) {
  const std::map<std::string, torch::Tensor> tensors = ReadTorchStateDict(kFixtures / file);
  const std::vector<ExpectedTensor> expected = ExpectedTensors(file);
  ASSERT_FALSE(expected.empty()) << file;
  EXPECT_EQ(tensors.size(), expected.size()) << file;
  for (const ExpectedTensor& tensor : expected) {
    SCOPED_TRACE(file + " " + tensor.name);
    const auto found = tensors.find(tensor.name);
    ASSERT_NE(found, tensors.end());
    const torch::Tensor values = found->second.to(torch::kDouble);
    EXPECT_EQ(PythonDtype(found->second.scalar_type()), tensor.dtype);
    EXPECT_EQ(Shape(found->second), tensor.shape);
    // The sum's order of additions may differ from Python's; the first value is exact.
    EXPECT_NEAR(values.sum().item<double>(), tensor.sum, 1e-12 * (1 + std::abs(tensor.sum)));
    EXPECT_EQ(values.flatten()[0].item<double>(), tensor.first);
  }
}

/// The message of the InputError that reading `path` throws ("no error" when none).
std::string ErrorOf(const fs::path& path) {
  try {
    ReadTorchStateDict(path);
  } catch (const InputError& error) {
    return error.what();
  }
  return "no error";
}

/// Checks that reading `path` throws an InputError naming the file and saying `what`.
void ExpectError(const fs::path& path, const std::string& what) {
  const std::string error = ErrorOf(path);
  EXPECT_NE(error.find(path.string()), std::string::npos) << error;
  EXPECT_NE(error.find(what), std::string::npos) << error;
}

std::string Bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void WriteBytes(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

/// Writes a torch zip archive with LibTorch's own writer (as torch.save does): records by name.
void WriteArchive(const fs::path& path,
                  const std::vector<std::pair<std::string, std::string>>& records) {
  caffe2::serialize::PyTorchStreamWriter writer(path.string());
  for (const auto& [name, bytes] : records) writer.writeRecord(name, bytes.data(), bytes.size());
  writer.writeEndOfFile();
}

// Pickle pieces, as Python's pickler writes them at protocol 2.
std::string Str(const std::string& text) {
  const auto size = static_cast<uint32_t>(text.size());
  return "X" + std::string(reinterpret_cast<const char*>(&size), 4) + text;
}
std::string Int(int64_t number) {
  return "\x8a\x08" + std::string(reinterpret_cast<const char*>(&number), 8);  // LONG1
}
std::string IntTuple(const std::vector<int64_t>& numbers) {
  std::string tuple = "(";
  for (const int64_t number : numbers) tuple += Int(number);
  return tuple + "t";
}
std::string Global(const std::string& module, const std::string& name) {
  return "c" + module + "\n" + name + "\n";
}

/// A pickled state dict {'w': tensor}, the tensor a view of storage '0' (`numel` elements of
/// torch.`storage_class`).
std::string TensorPickle(const std::string& storage_class, int64_t numel, int64_t offset,
                         const std::vector<int64_t>& size, const std::vector<int64_t>& stride) {
  return "\x80\x02}(" + Str("w") + Global("torch._utils", "_rebuild_tensor_v2") + "((" +
         Str("storage") + Global("torch", storage_class) + Str("0") + Str("cpu") + Int(numel) +
         "tQ" + Int(offset) + IntTuple(size) + IntTuple(stride) + "\x89" +
         Global("collections", "OrderedDict") + ")RtRu.";
}

/// Float32 values as a storage record's bytes.
std::string FloatRecord(const std::vector<float>& values) {
  return std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float));
}

TEST(TorchPickle, ReadsABareStateDictAsPythonDoes) { ExpectTensorsAsInPython("state_dict.pth"); }

TEST(TorchPickle, ReadsTheModelStateDictOfACheckpoint) {
  // Around it: the Adam state, a numpy.float64 loss and instances of
  // src.utils.statistics.Statistics.
  ExpectTensorsAsInPython("checkpoint.pth");
}

TEST(TorchPickle, ReadsPickleProtocol5) { ExpectTensorsAsInPython("checkpoint_protocol5.pth"); }

TEST(TorchPickle, CopiesViewsOfSharedStorages) {
  const auto tensors = ReadTorchStateDict(kFixtures / "state_dict.pth");
  const torch::Tensor& base = tensors.at("base");
  const torch::Tensor& slice = tensors.at("slice");
  EXPECT_TRUE(torch::equal(slice, base.narrow(0, 3, 4)));
  EXPECT_NE(slice.data_ptr(), base.data_ptr());
  EXPECT_TRUE(torch::equal(tensors.at("column"), tensors.at("matrix").select(1, 2)));
  // The transposed view, a parameter, stored with strides (1, 4) into the original's storage.
  const torch::Tensor& transposed = tensors.at("transposed");
  EXPECT_EQ(transposed.sizes(), (std::vector<int64_t>{4, 3}));
  EXPECT_TRUE(torch::equal(transposed, tensors.at("original").t()));
  EXPECT_EQ(tensors.at("half").scalar_type(), torch::kHalf);
  EXPECT_EQ(tensors.at("1.num_batches_tracked").dim(), 0);
}

TEST(TorchPickle, RebuildsAStridedViewWithAnOffset) {
  const fs::path dir = testing::FreshDir("torch_pickle_view");
  WriteArchive(dir / "view.pth", {{"data.pkl", TensorPickle("FloatStorage", 6, 1, {2, 2}, {3, 1})},
                                  {"data/0", FloatRecord({0, 1, 2, 3, 4, 5})}});
  const auto tensors = ReadTorchStateDict(dir / "view.pth");
  EXPECT_TRUE(torch::equal(tensors.at("w"), torch::tensor({{1.0f, 2.0f}, {4.0f, 5.0f}})));
}

TEST(TorchPickle, ReadsBoolStoragesAsZeroOrOne) {
  const fs::path dir = testing::FreshDir("torch_pickle_bool");
  WriteArchive(dir / "bool.pth", {{"data.pkl", TensorPickle("BoolStorage", 3, 0, {3}, {1})},
                                  {"data/0", std::string("\0\1\2", 3)}});
  const auto tensors = ReadTorchStateDict(dir / "bool.pth");
  EXPECT_TRUE(torch::equal(tensors.at("w"), torch::tensor({false, true, true})));
}

TEST(TorchPickle, RejectsFilesThatAreNoTorchZipArchives) {
  ExpectError(kFixtures / "legacy.pth",
              "legacy torch.save format: load and re-save it with torch.save(obj, path) in torch "
              ">= 1.6");
  ExpectError(kFixtures / "missing.pth", "no such file");
  ExpectError(kFixtures, "not a regular file");

  const fs::path dir = testing::FreshDir("torch_pickle_not_zip");
  const std::string state_dict = Bytes(kFixtures / "state_dict.pth");
  WriteBytes(dir / "truncated.pth", state_dict.substr(0, state_dict.size() / 2));
  ExpectError(dir / "truncated.pth", "not a torch.save file (not a zip archive, or truncated)");
  std::mt19937 random(7);
  std::string noise(4096, '\0');
  for (char& byte : noise) byte = static_cast<char>(random() & 0x7f);
  WriteBytes(dir / "random.pth", noise);
  ExpectError(dir / "random.pth", "not a torch.save file");
}

TEST(TorchPickle, RejectsARecordClaimingMoreBytesThanTheFileHas) {
  // LibTorch's reader would allocate the claimed size before reading the record.
  std::string zip = Bytes(kFixtures / "state_dict.pth");
  const size_t entry = zip.find("PK\1\2");
  ASSERT_NE(entry, std::string::npos);
  zip.replace(entry + 24, 4, "\xf0\xff\xff\x7f");
  const fs::path dir = testing::FreshDir("torch_pickle_claim");
  WriteBytes(dir / "claim.pth", zip);
  ExpectError(dir / "claim.pth",
              "record 'state_dict/data.pkl' claims more bytes than the file has");
}

TEST(TorchPickle, RejectsTopLevelObjectsOfNeitherShape) {
  ExpectError(kFixtures / "not_a_state_dict.pth", "holds a list, not a dict");
  const fs::path dir = testing::FreshDir("torch_pickle_shape");
  WriteArchive(dir / "epoch.pth", {{"data.pkl", "\x80\x02}(" + Str("epoch") + "K\x03" +
                                                    Str("loss") + "G?\xe0\0\0\0\0\0\0u."s}});
  ExpectError(dir / "epoch.pth",
              "neither a state dict (tensors only) nor a checkpoint (with "
              "'model_state_dict'); its keys: 'epoch', 'loss'");
  WriteArchive(dir / "model.pth", {{"data.pkl", "\x80\x02}(" + Str("model_state_dict") + "]u."}});
  ExpectError(dir / "model.pth", "'model_state_dict' is a list, not a dict");
  WriteArchive(dir / "empty.pth", {{"data.pkl", "\x80\x02}."}});
  ExpectError(dir / "empty.pth", "its keys: none");
}

TEST(TorchPickle, RejectsMalformedPickles) {
  ExpectError(kFixtures / "bad_pickle.pth", "data.pkl byte 11: unknown or unsupported opcode 0xff");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"\x80\x02"
       "a.",
       "data.pkl byte 2: stack underflow"},
      {"\x80\x02"
       "t.",
       "no MARK to pop to"},
      {"\x80\x02"
       "}",
       "truncated: the pickle ends without STOP"},
      {"\x80\x02X\x10\0\0\0ab."s, "truncated: needs 16 more bytes, 3 left"},
      {"\x80\x02"
       "h\x05.",
       "memo index 5 was never set"},
      {"\x80\x02\x8a\x09"
       "123456789.",
       "an integer of 9 bytes"},
      {"\x80\x07}.", "pickle protocol 7"},
      {"\x80\x02"
       "ctorch\nFloatStorage",
       "truncated: a line without its end"},
      {"\x80\x02K\x01)R.", "a call of a int"},
      {"\x80\x02}(K\x01u.", "a key without its value"},
      {"\x80\x02K\x01K\x02"
       "a.",
       "list items for a int"},
      {"\x80\x02"
       "I1\n.",
       "unknown or unsupported opcode 0x49"},
      {"\x80\x02"
       "(K\x01tQ.",
       "a persistent id that is not ('storage'"},
  };
  const fs::path dir = testing::FreshDir("torch_pickle_malformed");
  for (size_t i = 0; i < cases.size(); ++i) {
    const fs::path path = dir / ("case_" + std::to_string(i) + ".pth");
    WriteArchive(path, {{"data.pkl", cases[i].first}});
    ExpectError(path, cases[i].second);
  }
}

TEST(TorchPickle, SurvivesCyclesAndDeepNesting) {
  const fs::path dir = testing::FreshDir("torch_pickle_nesting");
  // A list that holds itself (no leak), and lists nested 100000 deep (no recursion).
  WriteArchive(dir / "cycle.pth", {{"data.pkl",
                                    "\x80\x02]q\x00h\x00"
                                    "a."s}});
  ExpectError(dir / "cycle.pth", "holds a list");
  WriteArchive(dir / "deep.pth", {{"data.pkl", "\x80\x02" + std::string(100000, ']') +
                                                   std::string(99999, 'a') + "."}});
  ExpectError(dir / "deep.pth", "holds a list");
}

TEST(TorchPickle, RejectsTensorsOutsideTheirStorage) {
  const fs::path dir = testing::FreshDir("torch_pickle_bounds");
  const std::string four = FloatRecord({1, 2, 3, 4});
  const std::vector<std::tuple<std::string, std::string, std::string>> cases = {
      {TensorPickle("FloatStorage", 4, 0, {4}, {1}), "", "storage record 'data/0' is missing"},
      {TensorPickle("FloatStorage", 8, 0, {8}, {1}), four, "has 16 bytes, too few for 8 Float"},
      {TensorPickle("FloatStorage", 4, 1, {4}, {1}), four,
       "reaches storage element 4, its storage has 4"},
      {TensorPickle("FloatStorage", 4, 0, {2, 2}, {2, 2}), four, "reaches storage element 4"},
      {TensorPickle("FloatStorage", 4, 5, {0}, {1}), four, "its storage has 4"},
      {TensorPickle("FloatStorage", 4, 0, {1 << 20}, {0}), four, "repeats elements of its storage"},
      {TensorPickle("FloatStorage", 4, 0, {int64_t{1} << 62, 8}, {1, 1}), four, "overflow 64 bits"},
      {TensorPickle("FloatStorage", 4, 0, {-1}, {1}), four, "holds a negative value"},
      {TensorPickle("FloatStorage", 4, 0, {4}, {1, 1}), four, "size and stride differ in length"},
      {TensorPickle("ComplexFloatStorage", 4, 0, {4}, {1}), four,
       "unsupported storage torch.ComplexFloatStorage"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const auto& [pickle, record, what] = cases[i];
    const fs::path path = dir / ("case_" + std::to_string(i) + ".pth");
    std::vector<std::pair<std::string, std::string>> records = {{"data.pkl", pickle}};
    if (!record.empty()) records.emplace_back("data/0", record);
    WriteArchive(path, records);
    ExpectError(path, what);
  }
}

TEST(TorchPickle, RejectsBigEndianFiles) {
  const fs::path dir = testing::FreshDir("torch_pickle_byteorder");
  WriteArchive(dir / "big.pth", {{"byteorder", "big"},
                                 {"data.pkl", TensorPickle("FloatStorage", 1, 0, {1}, {1})},
                                 {"data/0", FloatRecord({1})}});
  ExpectError(dir / "big.pth", "written on a big-endian machine");
  WriteArchive(dir / "little.pth", {{"byteorder", "little"},
                                    {"data.pkl", TensorPickle("FloatStorage", 1, 0, {1}, {1})},
                                    {"data/0", FloatRecord({1})}});
  EXPECT_EQ(ReadTorchStateDict(dir / "little.pth").at("w").item<float>(), 1.0f);
}

}  // namespace
}  // namespace vtrb::localization::learned
