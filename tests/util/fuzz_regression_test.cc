// Inputs the .npy / .npz fuzzers (fuzz/npy_fuzzer.cc, fuzz/npz_fuzzer.cc) found problems with.
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "core/util/json_fields.h"
#include "core/util/npz.h"
#include "tests/testing/fuzz_corpus.h"

namespace smd {
namespace {

// A float32 array holding 6.5e32: ToInt64 converted it with static_cast, which is undefined
// beyond int64's range (UBSan: "outside the range of representable values").
TEST(NpyFuzzRegression, ToInt64SaturatesFloatsOutsideInt64) {
  const std::string bytes = testing::FuzzCorpusFile("npy", "regress-float-to-int64.npy");
  ASSERT_FALSE(bytes.empty());
  absl::StatusOr<NpyArray> array = ParseNpy(bytes, "fuzz.npy");
  ASSERT_TRUE(array.ok()) << array.status();
  EXPECT_EQ(array->ToInt64().size(), 6u);

  const std::vector<double> values = {1e30, -1e30, std::nan(""), 3.7, -2.5, 9.3e18};
  const std::vector<int64_t> ints = MakeNpyArray({6}, values).ToInt64();
  constexpr int64_t kMax = std::numeric_limits<int64_t>::max();
  constexpr int64_t kMin = std::numeric_limits<int64_t>::min();
  EXPECT_EQ(ints, (std::vector<int64_t>{kMax, kMin, 0, 3, -2, kMax}));
  const std::vector<float> floats = {1e30f, 7.0f};
  EXPECT_EQ(MakeNpyArray({2}, floats).ToInt64(), (std::vector<int64_t>{kMax, 7}));
}

// The train_config fuzzer's input (fuzz/corpus/train_config/regress-weight-out-of-float-range):
// a loss weight of 1.67e110 became inf in a float field, which JSON cannot write back.
// Numbers outside their field's range are refused, naming the field.
TEST(JsonFieldsFuzzRegression, NumbersOutsideTheFieldsRangeAreRefused) {
  float weight = 0;
  int steps = 0;
  JsonFields fields;
  fields.Float("weight", &weight).Int("steps", &steps);
  for (const char* text : {R"({"weight": 1.67e110})", R"({"weight": -1e39})", R"({"steps": 3000000000})",
                           R"({"steps": -3000000000})"}) {
    absl::Status s = fields.Read(nlohmann::json::parse(text), "train.json");
    EXPECT_FALSE(s.ok()) << text;
    EXPECT_NE(s.message().find("out of range"), std::string::npos) << s;
  }
  EXPECT_TRUE(fields.Read(nlohmann::json::parse(R"({"weight": 3e38, "steps": 2147483647})"), "train.json").ok());
  EXPECT_EQ(steps, 2147483647);
}

}  // namespace
}  // namespace smd
