#include "librarian/common/yaml_fields.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "librarian/common/error.h"
#include "support/paths.h"

namespace librarian {
namespace {

using ::testing::HasSubstr;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(YamlFieldsTest, ReadsTypedValuesWithFallbacks) {
  const YamlFields root = YamlFields::load_string("a: 1.5\nb: 3\nc: hello\nd: true\ne: [1, 2, 3]\n", "t.yaml");
  EXPECT_DOUBLE_EQ(root.number("a", 0), 1.5);
  EXPECT_EQ(root.integer("b", 0), 3);
  EXPECT_EQ(root.text("c", ""), "hello");
  EXPECT_TRUE(root.boolean("d", false));
  EXPECT_EQ((root.numbers<3>("e", {0, 0, 0})), (std::array<double, 3>{1, 2, 3}));
  EXPECT_DOUBLE_EQ(root.number("missing", 7.0), 7.0);
}

TEST(YamlFieldsTest, UnknownKeyNamesFileLineAndKey) {
  const YamlFields root = YamlFields::load_string("name: x\nshelf:\n  widht: 2\n", "scene.yaml");
  const std::string message = error_of([&] { root.mapping("shelf").allow_only({"width"}); });
  EXPECT_THAT(message, HasSubstr("scene.yaml:3:"));
  EXPECT_THAT(message, HasSubstr("shelf.widht"));
  EXPECT_THAT(message, HasSubstr("allowed here: width"));
}

TEST(YamlFieldsTest, WrongTypeNamesTheKeyAndLine) {
  const YamlFields root = YamlFields::load_string("a: 1\nwidth: wide\n", "s.yaml");
  const std::string message = error_of([&] { root.number("width", 0); });
  EXPECT_THAT(message, HasSubstr("s.yaml:2:"));
  EXPECT_THAT(message, HasSubstr("width: expected a number"));
  EXPECT_THAT(error_of([&] { root.numbers<3>("a", {0, 0, 0}); }), HasSubstr("expected a list of 3 numbers"));
}

TEST(YamlFieldsTest, RangeCheckSaysTheBounds) {
  const YamlFields root = YamlFields::load_string("depth: 7\n", "s.yaml");
  EXPECT_THAT(error_of([&] { root.check_range("depth", root.number("depth", 0), 0.1, 1.0); }),
              HasSubstr("outside [0.1, 1]"));
}

TEST(YamlFieldsTest, SyntaxErrorHasItsLine) {
  const std::string message = error_of([] { YamlFields::load_string("a: 1\nb: [1, 2\nc: 3\n", "bad.yaml"); });
  EXPECT_THAT(message, HasSubstr("bad.yaml:"));
  EXPECT_THAT(message, HasSubstr("YAML syntax error"));
}

TEST(YamlFieldsTest, MissingAndEmptyFilesAreInputErrors) {
  EXPECT_THAT(error_of([] { YamlFields::load_file("/nonexistent/scene.yaml"); }),
              HasSubstr("/nonexistent/scene.yaml: cannot open file"));
  EXPECT_THAT(error_of([] { YamlFields::load_string("", "empty.yaml"); }), HasSubstr("empty.yaml: the file is empty"));
  EXPECT_THAT(error_of([] { YamlFields::load_string("- 1\n- 2\n", "list.yaml"); }), HasSubstr("expected a mapping"));
}

TEST(YamlFieldsTest, SequenceItemsCarryTheirIndex) {
  const YamlFields root = YamlFields::load_string("boxes:\n  - {a: 1}\n  - {b: 2}\n", "s.yaml");
  const auto items = root.sequence("boxes");
  ASSERT_EQ(items.size(), 2u);
  EXPECT_THAT(error_of([&] { items[1].allow_only({"a"}); }), HasSubstr("boxes[1].b"));
}

}  // namespace
}  // namespace librarian
