#include "librarian/lcc/shelf_key.h"

#include <gtest/gtest.h>

namespace librarian::lcc {
namespace {

std::string key(std::string_view text) { return shelf_key(parse_or_throw(text)); }

TEST(ShelfKeyTest, ByteOrderIsShelfOrder) {
  const std::vector<std::string> ordered = {"Q335 .W56 1992",
                                            "QA1 .L299",
                                            "QA1 .L3",
                                            "QA1 .L31",
                                            "QA76",
                                            "QA76 .C15",
                                            "QA76 .C15 1995",
                                            "QA76 .C15 1995 v.3",
                                            "QA76 .C15 1995 v.10",
                                            "QA76.5",
                                            "QH313 .S45 2001",
                                            "QL669.2 .I58 1987",
                                            "QL669.2 .I6",
                                            "TJ211 .V35 1992",
                                            "TJ211.4 .B87 1992"};
  for (std::size_t i = 0; i + 1 < ordered.size(); ++i) {
    EXPECT_LT(key(ordered[i]), key(ordered[i + 1])) << ordered[i] << " < " << ordered[i + 1];
  }
}

TEST(ShelfKeyTest, EqualPlacesHaveEqualKeysAndKeysArePrintable) {
  EXPECT_EQ(key("QA76.73.C15 1995"), key("QA 76.73 .C15 1995"));
  for (char c : key("QA76.73 .C15 S65 1995 v.3")) EXPECT_TRUE(c >= 0x20 && c < 0x7f);
  // the cutters and dates as one sequence of fields, closed by an empty one, then the captions
  EXPECT_EQ(key("QA76.73 .C15 1995"), "QA 0076 73  C15 1995  ");
  EXPECT_EQ(key("G4364 .C6 1922 .S3"), "G 4364   C6 1922 S3  ");
  EXPECT_EQ(key("M452 .B42 op.59-60 1990"), "M 0452   B42  op 000000059-000000060 1990 ");
}

TEST(ShelfKeyTest, TheRarerFormsFileWhereTheOrderPutsThem) {
  const std::vector<std::string> ordered = {
      "D570.3 .A1",         "D570.3 2d .K5",        "D570.3 77th .K5",      "G4364 .C6",       "G4364 .C6 1922",
      "G4364 .C6 1922 .S3", "G4364 .C6 1950",       "G4364 .C6 .S3",        "M452 .B42 B.64",  "M452 .B42 K.331",
      "M452 .B42 op.59",    "M452 .B42 op.59 1990", "M452 .B42 op.59 no.1", "M452 .B42 v.1-2", "M452 .B42 v.2"};
  for (std::size_t i = 0; i + 1 < ordered.size(); ++i) {
    EXPECT_LT(key(ordered[i]), key(ordered[i + 1])) << ordered[i] << " < " << ordered[i + 1];
  }
}

}  // namespace
}  // namespace librarian::lcc
