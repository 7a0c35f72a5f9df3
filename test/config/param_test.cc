// config/param.h's choice keys: an enum class with an EnumNames table reads, writes and checks as
// its names, strictly, and declares its choices once (in the table).
#include "config/param.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace quadloop::config {
namespace toy {

enum class Shape { kRound, kSquare, kLongThin };
inline const auto& EnumNames(Shape) {
  static constexpr EnumName<Shape> kNames[] = {
      {Shape::kRound, "round"}, {Shape::kSquare, "square"}, {Shape::kLongThin, "long_thin"}};
  return kNames;
}

enum class Untabled { kA, kB };

struct Section {
  Shape shape = Shape::kSquare;
  double size = 1.0;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("shape", &shape, {"", "", "what it looks like"});
    a->Visit("size", &size, {"m", "> 0", ""});
  }
};

struct BadlyDeclared {
  Shape shape = Shape::kRound;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("shape", &shape, {"", "round | square", "restates the table"});
  }
};

}  // namespace toy

namespace {

using toy::Shape;

TEST(ParamChoice, OnlyEnumsWithATableAreChoices) {
  EXPECT_TRUE(kIsChoice<Shape>);
  EXPECT_FALSE(kIsChoice<toy::Untabled>);
  EXPECT_FALSE(kIsChoice<int>);
  EXPECT_FALSE(kIsChoice<std::string>);
}

TEST(ParamChoice, NamesRoundTrip) {
  for (const auto& e : EnumNames(Shape{})) {
    EXPECT_EQ(ToString(e.value), e.name);
    Shape back = Shape::kRound;
    EXPECT_TRUE(FromString(e.name, &back)) << e.name;
    EXPECT_EQ(back, e.value) << e.name;
    EXPECT_EQ(ParseChoice<Shape>("shape", e.name), e.value);
  }
  EXPECT_EQ(ChoicesText<Shape>(), "round | square | long_thin");
}

TEST(ParamChoice, ParseIsStrict) {
  for (const char* bad : {"", "Round", "roun", "round ", " round", "squares", "1", "long-thin"}) {
    Shape out = Shape::kSquare;
    EXPECT_FALSE(FromString(bad, &out)) << "'" << bad << "'";
    EXPECT_EQ(out, Shape::kSquare) << "untouched on failure";
  }
  try {
    ParseChoice<Shape>("toy.shape", "oval");
    ADD_FAILURE() << "oval parsed";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "toy.shape: oval: allowed round | square | long_thin");
  }
  try {
    ParseChoice<Shape>("toy.shape", "");
    ADD_FAILURE() << "empty parsed";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "toy.shape: \"\": allowed round | square | long_thin");
  }
}

TEST(ParamChoice, ValueOutsideTheTableIsNamedByNumber) {
  const Shape cast = static_cast<Shape>(42);
  EXPECT_EQ(NameOf(cast), nullptr);
  EXPECT_EQ(ToString(cast), "42");
}

TEST(ParamChoice, CheckerRefusesValuesOutsideTheTable) {
  toy::Section ok;
  EXPECT_NO_THROW(CheckParams(ok));
  for (const auto& e : EnumNames(Shape{})) {
    ok.shape = e.value;
    EXPECT_NO_THROW(CheckParams(ok)) << e.name;
  }
  toy::Section bad;
  bad.shape = static_cast<Shape>(3);
  try {
    CheckParams(bad, "toy.");
    ADD_FAILURE() << "shape 3 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "toy.shape: 3: allowed round | square | long_thin");
  }
}

TEST(ParamChoice, ARangeBesideTheTableIsAProgrammerError) {
  try {
    CheckParams(toy::BadlyDeclared{});
    ADD_FAILURE() << "a restated range accepted";
  } catch (const std::invalid_argument& e) {
    ADD_FAILURE() << "a user-input error instead of a programmer error: " << e.what();
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("EnumNames"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace quadloop::config
