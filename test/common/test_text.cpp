// The shared text helpers (common/text.hpp, common/enum_names.hpp): what every parser of names and
// fields relies on.

#include "common/enum_names.hpp"
#include "common/text.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace forearm {
namespace {

TEST(Text, TrimRemovesSpacesTabsAndLineEndsAtBothEndsOnly) {
  EXPECT_EQ(trim("  a b\t\r\n"), "a b");
  EXPECT_EQ(trim("\t\n "), "");
  EXPECT_EQ(trim(""), "");
  EXPECT_EQ(trim("x"), "x");
}

TEST(Text, PrefixesAndSuffixes) {
  EXPECT_TRUE(starts_with("udpm://239.255.76.67", "udpm://"));
  EXPECT_FALSE(starts_with("udp", "udpm://"));
  EXPECT_TRUE(ends_with("rec.csv", ".csv"));
  EXPECT_FALSE(ends_with("csv", ".csv"));
  EXPECT_TRUE(ends_with("a", ""));
}

TEST(Text, ToDoubleTakesOnlyAWholeFiniteNumber) {
  EXPECT_EQ(to_double("1.5"), 1.5);
  EXPECT_EQ(to_double(" -2e-3 "), -2e-3);
  EXPECT_EQ(to_double("\t7"), 7.0);
  for (const char* bad : {"", " ", "1.5x", "x1", "1,5", "nan", "inf", "-inf", "1e999", "1 2"})
    EXPECT_FALSE(to_double(bad).has_value()) << "'" << bad << "'";
}

TEST(Text, ParseDoubleNamesWhatAndTheTextInItsError) {
  EXPECT_EQ(parse_double("0.25", "--gain"), 0.25);
  try {
    parse_double("fast", "--gain");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "--gain: 'fast' is not a number");
  }
}

enum class Colour { kRed, kGreen, kBlue };
constexpr EnumNames<Colour, 3> kColourNames{
    {{Colour::kRed, "red"}, {Colour::kGreen, "green"}, {Colour::kBlue, "blue"}}};

TEST(EnumNames, EveryValueReadsBackFromItsName) {
  for (Colour c : {Colour::kRed, Colour::kGreen, Colour::kBlue})
    EXPECT_EQ(enum_from_name(kColourNames, enum_name(kColourNames, c)), c);
  EXPECT_STREQ(enum_name(kColourNames, Colour::kGreen), "green");
}

TEST(EnumNames, UnknownNamesAndValuesAreSaidSo) {
  EXPECT_FALSE(enum_from_name(kColourNames, "Red").has_value());  // names are exact
  EXPECT_FALSE(enum_from_name(kColourNames, "").has_value());
  EXPECT_STREQ(enum_name(kColourNames, static_cast<Colour>(7)), "?");
  EXPECT_EQ(enum_name_list(kColourNames), "red, green, blue");
  EXPECT_EQ(enum_name_list(kColourNames, " | "), "red | green | blue");
}

}  // namespace
}  // namespace forearm
