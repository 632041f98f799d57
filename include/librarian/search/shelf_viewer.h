#pragma once
/// @file
/// What the bookcase search asks of the robot: views of shelves. The search decides where to
/// look; a viewer moves the base and the arm there, images the books and reads their labels.
/// The robot's viewer (tasks) does it with the cameras and the OCR; tests feed scripted codes.

#include <functional>
#include <string>
#include <vector>

namespace librarian::search {

/// One shelf of one bookcase: module 0 is the leftmost seen from the front, shelf 0 the top.
struct ShelfPlace {
  std::string bookcase;
  int module = 0;
  int shelf = 0;
  auto operator<=>(const ShelfPlace&) const = default;
};

/// "A2 module 1 shelf 6", for people.
std::string to_string(const ShelfPlace& place);

/// A label read on a shelf.
struct SeenLabel {
  /// The reading as a canonical call number; empty when nothing that parses was read.
  std::string text;
  /// Probability that `text` is right, in [0, 1].
  double confidence = 0.0;
  /// m, the label's centre from the module's left inner side, along the shelf.
  double position = 0.0;
};

/// The robot's eyes on the shelves, as the search uses them. Each call may move the base and
/// the arm; the viewer keeps count of what it costs. Calls throw only for failures of the
/// robot (RuntimeError): a shelf with no books is an empty answer, not an error.
class ShelfViewer {
 public:
  virtual ~ShelfViewer() = default;
  /// One view of `place` from `from` (m from the module's left inner side) rightwards: the
  /// labels in it, left to right. At from = 0 it shows the shelf's first books.
  virtual std::vector<SeenLabel> view(const ShelfPlace& place, double from) = 0;
  /// A continuous sweep along `place` from `from` to `to` (m, from < to): `on_label` gets each
  /// label once, left to right, as soon as it is read, and returns false to stop the sweep.
  virtual void sweep(const ShelfPlace& place, double from, double to,
                     const std::function<bool(const SeenLabel&)>& on_label) = 0;
  /// The label at `position` of `place` looked at again from closer: its better reading (the
  /// same label, possibly with another text and confidence).
  virtual SeenLabel look_closer(const ShelfPlace& place, const SeenLabel& label) = 0;
  /// Seconds on the robot's clock, for the observations' time stamps.
  virtual double now() const = 0;
  /// Whether the robot can look at `place` at all (its labels within the camera's reach). The
  /// search does not ask for views of a place it cannot see, and says when the book would be
  /// there.
  virtual bool can_view(const ShelfPlace& /*place*/) const { return true; }
};

}  // namespace librarian::search
