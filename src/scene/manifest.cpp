#include "librarian/scene/manifest.h"

namespace librarian::scene {

namespace {

nlohmann::json label_style_json(const LabelStyle& style) {
  return {{"layout", to_string(style.layout)},
          {"text_scale", style.text_scale},
          {"paper", style.paper},
          {"ink", style.ink},
          {"ink_strength", style.ink_strength},
          {"left_aligned", style.left_aligned},
          {"border", style.border},
          {"rotation", style.rotation},
          {"offset", style.offset},
          {"smudges", style.smudges}};
}

}  // namespace

nlohmann::json manifest_json(const SceneDescription& scene, const World& world, std::uint64_t seed) {
  using nlohmann::json;
  json bookcases = json::array();
  for (const auto& [id, first] : world.library.first_call_numbers)
    bookcases.push_back({{"id", id}, {"first_call_number", first}});
  json books = json::array();
  for (const GeneratedBook& b : world.library.books) {
    json corners = json::array();
    for (const auto& c : b.label_corners) corners.push_back({c[0], c[1], c[2]});
    books.push_back({{"id", b.id},
                     {"call_number", b.call_number},
                     {"title", b.title},
                     {"author", b.author},
                     {"bookcase", b.bookcase},
                     {"module", b.module},
                     {"shelf", b.shelf},
                     {"slot", b.slot},
                     {"pose", {{"position", b.position}, {"quaternion", b.quaternion}}},
                     {"size", b.size},
                     {"label_corners", corners},
                     {"label_size", b.label_size},
                     {"font", b.font},
                     {"label_brightness", b.label_brightness},
                     {"label_style", label_style_json(b.label_style)},
                     {"mass", b.mass},
                     {"dynamic", b.dynamic},
                     {"touchable", b.touchable},
                     {"flags",
                      {{"misplaced", b.flags.misplaced},
                       {"tilted", b.flags.tilted},
                       {"pressed", b.flags.pressed},
                       {"faded_label", b.flags.faded_label},
                       {"missing", b.flags.missing}}}});
  }
  return {{"scene", scene.name}, {"seed", seed}, {"bookcases", bookcases}, {"books", books}};
}

}  // namespace librarian::scene
