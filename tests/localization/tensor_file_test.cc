#include "localization/learned/tensor_file.h"

#include <gtest/gtest.h>

#include <cstring>

#include "robot/util/fnv1a.h"
#include "robot/util/input_error.h"

namespace vtrb::localization::learned {
namespace {

std::string ErrorOf(std::string_view bytes) {
  try {
    DecodeTensorFile(bytes, "tensor file 'T'");
  } catch (const InputError& error) {
    return error.what();
  }
  return "no error";
}

/// `bytes` with their checksum recomputed: a crafted file that passes it, to reach the field
/// checks behind it.
std::string Resealed(std::string bytes) {
  bytes.resize(bytes.size() - 8);
  const uint64_t checksum = Fnv1a64(bytes);
  bytes.append(reinterpret_cast<const char*>(&checksum), 8);
  return bytes;
}

template <typename T>
void Put(std::string& bytes, size_t at, T value) {
  std::memcpy(bytes.data() + at, &value, sizeof value);
}

NamedTensors Sample() {
  torch::manual_seed(3);
  return {{"weights", torch::randn({2, 3, 4})},
          {"half", torch::randn({5}).to(torch::kHalf)},
          {"double scalar", torch::tensor(2.5, torch::kFloat64)},
          {"counts", torch::tensor({int64_t{-7}, int64_t{1} << 40})},
          {"empty", torch::zeros({0, 3})}};
}

TEST(TensorFile, RoundTripsEveryDtypeRankAndEmptyTensorExactly) {
  const NamedTensors tensors = Sample();
  const std::string bytes = EncodeTensorFile(tensors);
  EXPECT_EQ(bytes, EncodeTensorFile(tensors));
  ASSERT_TRUE(IsTensorFile(bytes));
  const auto read = DecodeTensorFile(bytes, "T");
  ASSERT_EQ(read.size(), tensors.size());
  for (const auto& [name, tensor] : tensors) {
    ASSERT_EQ(read.count(name), 1u) << name;
    EXPECT_EQ(read.at(name).scalar_type(), tensor.scalar_type()) << name;
    EXPECT_EQ(read.at(name).sizes(), tensor.sizes()) << name;
    EXPECT_TRUE(torch::equal(read.at(name), tensor)) << name;
  }
  // A non-contiguous view is written as its elements.
  const torch::Tensor transposed = torch::arange(6, torch::kFloat32).reshape({2, 3}).t();
  const auto view = DecodeTensorFile(EncodeTensorFile({{"t", transposed}}), "T");
  EXPECT_TRUE(torch::equal(view.at("t"), transposed));
}

TEST(TensorFile, EveryFlippedByteAndEveryTruncationIsAnInputError) {
  const std::string bytes = EncodeTensorFile(Sample());
  for (size_t at = 0; at < bytes.size(); ++at) {
    std::string damaged = bytes;
    damaged[at] ^= 0x10;
    EXPECT_NE(ErrorOf(damaged).find("tensor file 'T'"), std::string::npos) << at;
  }
  for (size_t size = 0; size < bytes.size(); size += 7) {
    EXPECT_NE(ErrorOf(bytes.substr(0, size)).find("tensor file 'T'"), std::string::npos) << size;
  }
  EXPECT_NE(ErrorOf(bytes.substr(0, bytes.size() - 1)).find("checksum"), std::string::npos);
}

TEST(TensorFile, FieldsOutOfRangeBehindAValidChecksumNameTheirOffset) {
  // One float32 tensor "w" of shape [2]: magic 0-7, version 8, count 12, name length 16, name 18,
  // dtype 19, dimensions 20, size 21-28, elements 29-36, checksum 37.
  const std::string bytes = EncodeTensorFile({{"w", torch::ones({2})}});
  ASSERT_EQ(bytes.size(), 45u);

  std::string huge = bytes;
  Put<uint64_t>(huge, 21, uint64_t{1} << 62);  // no allocation of 2^64 bytes is attempted
  EXPECT_NE(ErrorOf(Resealed(huge)).find("byte offset 29 (dimension size)"), std::string::npos);

  std::string version = bytes;
  Put<uint32_t>(version, 8, 9);
  EXPECT_NE(ErrorOf(Resealed(version)).find("format version"), std::string::npos);

  std::string count = bytes;
  Put<uint32_t>(count, 12, 2);
  EXPECT_NE(ErrorOf(Resealed(count)).find("truncated"), std::string::npos);

  std::string dtype = bytes;
  Put<uint8_t>(dtype, 19, 9);
  EXPECT_NE(ErrorOf(Resealed(dtype)).find("(dtype)"), std::string::npos);

  std::string rank = bytes;
  Put<uint8_t>(rank, 20, 9);
  EXPECT_NE(ErrorOf(Resealed(rank)).find("(dimensions)"), std::string::npos);

  std::string name = bytes;
  Put<char>(name, 18, '\0');
  EXPECT_NE(ErrorOf(Resealed(name)).find("NUL"), std::string::npos);

  std::string trailing = bytes;
  trailing.insert(37, "xy");
  EXPECT_NE(ErrorOf(Resealed(trailing)).find("2 bytes after the last tensor"), std::string::npos);

  // Two tensors of one name, written by hand (the encoder refuses them).
  std::string twice = bytes.substr(0, 37);
  Put<uint32_t>(twice, 12, 2);
  twice += bytes.substr(16, 21);
  twice.append(8, '\0');
  EXPECT_NE(ErrorOf(Resealed(twice)).find("given twice"), std::string::npos);
}

TEST(TensorFile, TheEncoderRefusesWhatTheFormatCannotHold) {
  EXPECT_THROW(EncodeTensorFile({{"a", torch::ones({1})}, {"a", torch::ones({1})}}),
               std::invalid_argument);
  EXPECT_THROW(EncodeTensorFile({{"", torch::ones({1})}}), std::invalid_argument);
  EXPECT_THROW(EncodeTensorFile({{"b", torch::ones({1}, torch::kInt32)}}), std::invalid_argument);
  EXPECT_THROW(EncodeTensorFile({{std::string(1025, 'n'), torch::ones({1})}}),
               std::invalid_argument);
}

}  // namespace
}  // namespace vtrb::localization::learned
