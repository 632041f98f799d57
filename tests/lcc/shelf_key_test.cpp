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
  EXPECT_EQ(key("QA76.73 .C15 1995"), "QA 0076 73  C15   1995 ");
}

}  // namespace
}  // namespace librarian::lcc
