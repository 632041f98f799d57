#include "librarian/controllers/book_grasp.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "librarian/common/error.h"

namespace librarian::controllers {
namespace {

// A shelf seen along the task frame, for the state machine alone: the target spans
// [left, right] in x, with gaps of `gap` on each side and neighbours beyond; spines at
// z = spine. The nails are springs against whatever they press on; the jaws move at the
// commanded speed and stop on the book.
struct FakeShelf {
  double left = 0.0, right = 0.02, gap = 0.003, spine = 0.05;
  std::optional<double> right_gap;  // when not the same as the left one
  double stiffness = 3000.0;        // N/m, books and nails
  bool book_comes_out = true;       // false: the book is stuck, the nails slip
  // a left gap narrower than the nail: its neighbour stands proud of the spine and holds a nail
  // that slides onto its side; a push of part_force there parts the books (they open to the
  // nail's thickness and a little more); 0: no such seam
  double part_force = 0.0;
  double left_drag = 0.0;  // N, the push a left nail wedged in its gap feels going on in
  // a right gap narrower than the nail whose neighbour gives way sideways: pressed past the
  // book's side by this push, it opens to let the nail in; 0: none
  double right_part_force = 0.0;
  // N: a light book on a slippery board slides back under a nail that pushes its spine this
  // hard (0: it stays); spine_moved is how far it went
  double slide_back_force = 0.0;
  double spine_moved = 0.0;
  // m: the left neighbour's spine stands this far behind the book's (0: level); a nail wholly
  // past the seam rests on it, and one deeper than the book's front meets the book's side
  double left_recess = 0.0;
  // m: the book gives way this far, once, when the right nail first presses its spine with
  // 0.6 N (a touch that lifts off, as a book turning under the nail makes it); 0: it does not
  double right_touch_yield = 0.0;
  // m: the right neighbour's spine stands this far behind the book's, across a seam narrower
  // than the nail (0: level); a right nail past the book's side rests on it, and it never parts
  double right_recess = 0.0;
  double book_weight = 3.0;  // N, hanging on the tool once lifted
  GripperGeometry g;

  Eigen::Vector3d tool{0.0, 0.0, 0.0};
  double width = 0.01;
  double width_target = 0.01, width_speed = 0.05, width_force = 20.0;
  double width_rate = 0.0;  // m/s, the opening's rate over the last step, as the jaws' encoder gives it
  double book_z = 0.0;      // how far the book has come out (m, negative z)
  bool held = false;

  double left_nail_left() const { return tool.x() - 0.5 * width - g.nail_thickness; }
  double left_nail_right() const { return tool.x() - 0.5 * width; }
  double right_nail_left() const { return tool.x() + 0.5 * width; }
  double right_nail_right() const { return tool.x() + 0.5 * width + g.nail_thickness; }
  bool in_left_gap() const { return left_nail_left() >= left - gap - 1e-9 && left_nail_right() <= left + 1e-9; }
  bool in_right_gap() const {
    return right_nail_left() >= right - 1e-9 && right_nail_right() <= right + right_gap.value_or(gap) + 1e-9;
  }

  GraspInputs inputs(double t) const {
    GraspInputs in;
    in.time = t;
    in.position = tool;
    in.gripper_width = width;
    in.gripper_speed = width_rate;
    double push = 0.0;
    const double front = spine - book_z;
    if (!held) {
      const double left_tip = tool.z() + g.left_nail_lead - spine;
      const double right_tip = tool.z() - spine;
      const bool past_seam = left_nail_right() <= left - gap + 1e-9;
      const bool beside_book = left_recess > 0.0 && left_tip > 0.5 * left_recess && left_nail_right() > left;
      if (left_recess > 0.0 && past_seam) {
        if (left_tip > left_recess) push += stiffness * (left_tip - left_recess);
      } else if (beside_book) {
        in.force.x() -= 10.0 * stiffness * (left_nail_right() - left);  // a book's side barely gives
        // still over the neighbour's spine, until the books part
        if (left_tip > left_recess && left_nail_left() < left - gap) push += stiffness * (left_tip - left_recess);
      } else if (left_tip > 0.0 && !in_left_gap()) {
        push += stiffness * left_tip;
      }
      if (right_recess > 0.0 && right_nail_left() >= right - 1e-9) {
        if (right_tip > right_recess) push += stiffness * (right_tip - right_recess);
      } else if (right_tip > 0.0 && !in_right_gap()) {
        push += stiffness * right_tip;
      }
      // a nail in its gap that the opening presses on a neighbour
      if (left_tip > 0.005 && left_nail_left() < left - gap)
        in.force.x() += stiffness * (left - gap - left_nail_left());
      if (left_tip > 0.005 && in_left_gap()) push += left_drag;
      // at a seam narrower than the nail, the proud neighbour's side holds it
      if (part_force > 0.0 && left_recess == 0.0 && left_tip > -0.002 && left_nail_left() < left - gap) {
        in.force.x() += stiffness * (left - gap - left_nail_left());
      }
    } else if (tool.y() < -0.004) {
      in.force.y() = book_weight;
    }
    (void)front;
    in.force.z() = -push;
    return in;
  }

  void apply(const GraspOutput& out, double dt) {
    // pressed hard enough at the seam, the books part
    if (part_force > 0.0 && -inputs(0.0).force.z() > part_force && left_nail_left() < left - gap + 1e-4 &&
        left_nail_right() > left - gap) {
      gap = g.nail_thickness + 1e-4;
      tool.x() = std::min(tool.x(), left + 0.5 * width);
      part_force = 0.0;
    }
    if (right_part_force > 0.0 && -inputs(0.0).force.z() > right_part_force && right_nail_left() > right - 1e-4) {
      right_gap = std::max(right_nail_left() - right, 0.0) + g.nail_thickness + 1e-4;
      right_part_force = 0.0;
    }
    if (right_touch_yield > 0.0 && stiffness * (tool.z() - spine) > 0.6 && !in_right_gap()) {
      spine += right_touch_yield;
      right_touch_yield = 0.0;
    }
    tool += out.twist.head<3>() * dt;
    const double on_spine = tool.z() + g.left_nail_lead - spine;
    if (slide_back_force > 0.0 && !in_left_gap() && stiffness * on_spine > slide_back_force) {
      const double back = on_spine - slide_back_force / stiffness;
      spine += back;
      spine_moved += back;
    }
    if (out.gripper) {
      width_target = out.gripper->width;
      width_speed = out.gripper->speed;
      width_force = out.gripper->force;
    }
    const double step = width_speed * dt;
    const double book = right - left;
    double next = width + std::clamp(width_target - width, -step, step);
    // closing on the book: the nails stop at its sides, and hold it unless they only touch
    // (the wedge's lean)
    if (width >= book - 1e-9 && next < book && tool.z() + g.left_nail_lead > spine - book_z) {
      next = book;
      held = width_force > 5.0;
    }
    if (next > book + 1e-4) held = false;
    width_rate = (next - width) / dt;
    width = next;
    // held, the book comes out with the tool, and goes back in with it (no further than it stood)
    if (held && book_comes_out) book_z = std::max(0.0, book_z - out.twist[axis::vz] * dt);
  }
};

// a 20 mm book with a narrow left gap and a 3 mm right one, the left nail 3.5 mm right of the
// book's left side and 5 cm before the spines
FakeShelf narrow_left_gap(double gap) {
  FakeShelf shelf;
  shelf.gap = gap;
  shelf.right_gap = 0.003;
  shelf.tool = {0.0035 + 0.005 + 0.0015, 0.0, -0.05};
  return shelf;
}

// a book `width` wide with 3 mm gaps, the left nail 3 mm right of its left side and 5 cm
// before the spines
FakeShelf book_of_width(double width) {
  FakeShelf shelf;
  shelf.right = width;
  shelf.tool = {0.003 + 0.005 + 0.0015, 0.0, -0.05};
  return shelf;
}

// a 35 mm book whose right seam, 0.2 mm, is narrower than the nail (its left gap is 3 mm)
FakeShelf narrow_right_seam() {
  FakeShelf shelf = book_of_width(0.035);
  shelf.right_gap = 0.0002;
  return shelf;
}

constexpr double kCycle = 0.002;  // s, the controller's period

// one control cycle as a test watches it: the phase before the step, what went in and out
// (the shelf is not yet moved by the output)
struct Cycle {
  double t;
  GraspPhase before;
  const GraspInputs& in;
  const GraspOutput& out;
};

// runs the machine on the shelf until it ends, `watch` returns false, or `limit` seconds pass
void drive(BookGrasp& grasp, FakeShelf& shelf, const std::function<bool(const Cycle&)>& watch, bool converged = true,
           double limit = 60.0) {
  for (double t = 0.0; t < limit && !grasp.finished(); t += kCycle) {
    GraspInputs in = shelf.inputs(t);
    in.vision_converged = converged;
    const GraspPhase before = grasp.phase();
    const GraspOutput out = grasp.step(in);
    const bool go_on = watch({t, before, in, out});
    shelf.apply(out, kCycle);
    if (!go_on) break;
  }
}

GraspPhase run(BookGrasp& grasp, FakeShelf& shelf, bool converged = true, double limit = 60.0) {
  drive(
      grasp, shelf, [](const Cycle&) { return true; }, converged, limit);
  return grasp.phase();
}

// a 0.2 mm left seam beside a neighbour standing `recess` behind the book, parted by a 3 N push
FakeShelf seam_beside_recess(double recess) {
  FakeShelf shelf = narrow_left_gap(0.0002);
  shelf.left_recess = recess;
  shelf.part_force = 3.0;
  return shelf;
}

// whether an event's note contains `part`
bool noted(const BookGrasp& grasp, const std::string& part) {
  return std::any_of(grasp.events().begin(), grasp.events().end(),
                     [&](const GraspEvent& e) { return e.note.find(part) != std::string::npos; });
}

bool visited(const BookGrasp& grasp, GraspPhase phase) {
  return std::any_of(grasp.events().begin(), grasp.events().end(),
                     [&](const GraspEvent& e) { return e.phase == phase; });
}

TEST(BookGraspTest, InsertsBothNailsExtractsRegraspsAndHolds) {
  FakeShelf shelf;
  shelf.tool = {0.0035 + 0.005 + 0.0015, 0.0, -0.05};  // left nail 3.5 mm right of the book's left side
  shelf.width = shelf.width_target = 0.01;
  BookGrasp grasp;
  EXPECT_EQ(run(grasp, shelf), GraspPhase::done) << grasp.failure();
  for (GraspPhase p :
       {GraspPhase::left_nail, GraspPhase::right_nail, GraspPhase::close, GraspPhase::extract, GraspPhase::release,
        GraspPhase::regrasp, GraspPhase::grip, GraspPhase::pull_out, GraspPhase::hold}) {
    EXPECT_TRUE(visited(grasp, p)) << to_string(p);
  }
  ASSERT_TRUE(grasp.contact_depth());
  EXPECT_NEAR(*grasp.contact_depth() + shelf.g.left_nail_lead, shelf.spine, 0.001);
  EXPECT_NEAR(grasp.held_width(), shelf.right - shelf.left, 1e-6);
  EXPECT_TRUE(grasp.succeeded());
  EXPECT_FALSE(grasp.refused());
  EXPECT_EQ(grasp.failure_code(), GraspFailure::none);
}

TEST(BookGraspTest, TheLeftNailFollowsTheSpineIntoTheGap) {
  FakeShelf shelf;
  shelf.tool = {0.006 + 0.005 + 0.0015, 0.0, -0.03};
  GraspParameters p;
  BookGrasp grasp(p);
  const double dt = 0.002;
  double x_when_in = 0.0;
  for (double t = 0.0; t < 20.0 && grasp.phase() != GraspPhase::right_nail; t += dt) {
    GraspInputs in = shelf.inputs(t);
    in.vision_converged = true;
    shelf.apply(grasp.step(in), dt);
    x_when_in = shelf.left_nail_left();
  }
  ASSERT_EQ(grasp.phase(), GraspPhase::right_nail);
  // in the gap, 2 cm past first contact
  EXPECT_TRUE(shelf.in_left_gap());
  EXPECT_LT(x_when_in, shelf.left);
  EXPECT_NEAR(shelf.tool.z(), *grasp.contact_depth() + p.push.left_nail_depth, 0.002);
}

TEST(BookGraspTest, TheRightNailOpensTheGripperUntilItFindsItsGap) {
  FakeShelf shelf = book_of_width(0.035);  // a 3.5 cm book, the jaws at 1 cm
  BookGrasp grasp;
  const double dt = 0.002;
  for (double t = 0.0; t < 30.0 && grasp.phase() != GraspPhase::close && !grasp.finished(); t += dt) {
    GraspInputs in = shelf.inputs(t);
    in.vision_converged = true;
    shelf.apply(grasp.step(in), dt);
  }
  ASSERT_EQ(grasp.phase(), GraspPhase::close) << grasp.failure();
  EXPECT_TRUE(shelf.in_left_gap());
  EXPECT_TRUE(shelf.in_right_gap());
  EXPECT_GT(shelf.width, 0.035);
  EXPECT_NEAR(shelf.tool.z(), *grasp.contact_depth() + GraspParameters{}.push.both_nails_depth, 0.002);
}

TEST(BookGraspTest, ThePushNeverComesBackAtFullSpeedNearASpine) {
  // the limit cycle this prevents: a nail bounced off a spine, came back at the phase's full
  // speed and knocked again, driving the book into the shelf
  FakeShelf shelf;
  shelf.tool = {0.006 + 0.005 + 0.0015, 0.0, -0.03};
  const GraspParameters p;
  BookGrasp grasp(p);
  double previous_vz = 0.0;
  int near_spine_and_free = 0;
  drive(
      grasp, shelf,
      [&](const Cycle& c) {
        const double vz = c.out.twist[axis::vz];
        if (c.before == GraspPhase::left_nail || c.before == GraspPhase::right_nail) {
          EXPECT_LE(vz - previous_vz, p.push.acceleration * kCycle + 1e-12) << "t " << c.t;
          const bool free = -c.in.force.z() < p.push.free_force;
          const double right_spine = *grasp.contact_depth() + grasp.nail_lead();
          if (free && std::abs(c.in.position.z() - right_spine) < p.push.contact_zone - 1e-4) {
            ++near_spine_and_free;
            EXPECT_LE(vz, p.push.contact_zone_speed + 1e-12) << "t " << c.t;
          }
        }
        previous_vz = vz;
        return grasp.phase() != GraspPhase::close;
      },
      true, 30.0);
  EXPECT_EQ(grasp.phase(), GraspPhase::close) << grasp.failure();
  EXPECT_GT(near_spine_and_free, 10);  // the right nail's approach to its spine was checked
}

TEST(BookGraspTest, TheRegraspSlidesTheNailsBackBesideTheBook) {
  FakeShelf shelf;
  shelf.tool = {0.0035 + 0.005 + 0.0015, 0.0, -0.05};
  const GraspParameters p;
  BookGrasp grasp(p);
  std::optional<double> pulled_at_release, tool_z_at_grip, width_at_regrasp;
  double previous_vz = 0.0;
  drive(grasp, shelf, [&](const Cycle& c) {
    if (c.before == GraspPhase::extract) {
      // the pull starts and stops gently: a held book's inertia would slip the nails
      EXPECT_LE(std::abs(c.out.twist[axis::vz] - previous_vz), p.extraction.move_acceleration * kCycle + 1e-12)
          << "t " << c.t;
    }
    if (c.before != GraspPhase::release && grasp.phase() == GraspPhase::release) pulled_at_release = shelf.book_z;
    if (c.before == GraspPhase::regrasp) width_at_regrasp = std::max(width_at_regrasp.value_or(0.0), shelf.width);
    if (c.before != GraspPhase::grip && grasp.phase() == GraspPhase::grip) tool_z_at_grip = shelf.tool.z();
    previous_vz = c.out.twist[axis::vz];
    return true;
  });
  ASSERT_EQ(grasp.phase(), GraspPhase::done) << grasp.failure();
  ASSERT_TRUE(pulled_at_release && tool_z_at_grip && width_at_regrasp);
  EXPECT_NEAR(*pulled_at_release, p.extraction.first_pull, 0.002);
  // barely wider than the book, so the nails go back into their gaps
  EXPECT_NEAR(*width_at_regrasp, grasp.held_width() + p.extraction.release_clearance, 1e-6);
  EXPECT_NEAR(*tool_z_at_grip, *grasp.contact_depth() + p.extraction.regrasp_reentry, 0.002);
}

TEST(BookGraspTest, StopsOpeningPastTheRecordedWidthWhenTheRightGapIsTooNarrow) {
  // a right gap narrower than the nail: without the book's recorded width the jaws open on
  // toward the next gap, round the neighbour
  FakeShelf shelf;
  shelf.right_gap = 0.0002;
  shelf.tool = {0.0035 + 0.005 + 0.0015, 0.0, -0.05};
  const double recorded = shelf.right - shelf.left;
  BookGrasp grasp(GraspParameters{}, recorded);
  double widest_before_retreat = 0.0;
  drive(grasp, shelf, [&](const Cycle& c) {
    if (c.before != GraspPhase::retreat) widest_before_retreat = std::max(widest_before_retreat, shelf.width);
    return true;
  });
  EXPECT_EQ(grasp.phase(), GraspPhase::failed);
  EXPECT_NE(grasp.failure().find("no gap at the right of the book: the books do not part"), std::string::npos)
      << grasp.failure();
  EXPECT_EQ(grasp.failure_code(), GraspFailure::books_do_not_part) << grasp.failure();
  EXPECT_LE(widest_before_retreat, recorded + GraspParameters{}.right_nail.width_tolerance + 0.001);
  EXPECT_THROW(BookGrasp(GraspParameters{}, 0.0), InputError);
}

TEST(BookGraspTest, TheSlideStopsWhereTheBooksLeftSideMustBe) {
  // a left gap narrower than the nail: the slide must not go on round the neighbour. The
  // label (15 mm) is on the 20 mm spine, so the side is at most 5 mm left of its edge
  FakeShelf shelf = narrow_left_gap(0.0002);
  const GraspParameters p;
  BookGrasp grasp(p, shelf.right - shelf.left, 0.015);
  double start_x = 0.0, leftmost = 1.0;
  drive(grasp, shelf, [&](const Cycle& c) {
    if (c.before == GraspPhase::reach) start_x = shelf.tool.x();
    if (c.before == GraspPhase::left_nail) leftmost = std::min(leftmost, shelf.tool.x());
    return true;
  });
  EXPECT_NE(grasp.failure().find("no gap at the left of the book within 9.0"), std::string::npos) << grasp.failure();
  EXPECT_EQ(grasp.failure_code(), GraspFailure::no_gap);
  EXPECT_LE(start_x - leftmost, 0.005 + p.slide.margin + 0.0005);
  EXPECT_THROW(BookGrasp(p, 0.02, -0.01), InputError);
}

TEST(BookGraspTest, TheSlideSlowsWhereTheBooksSideIsExpected) {
  // a 20 mm book with a 15 mm label: its side is 2.5 mm left of the label's edge, about 3 mm
  // from where the nail starts; the slide goes slowly from 2 mm before it
  FakeShelf shelf = narrow_left_gap(0.0008);
  const GraspParameters p;
  BookGrasp grasp(p, shelf.right - shelf.left, 0.015);
  double start_x = 0.0, fastest_near_side = 0.0;
  drive(grasp, shelf, [&](const Cycle& c) {
    if (c.before == GraspPhase::reach) start_x = shelf.tool.x();
    if (c.before == GraspPhase::left_nail && start_x - shelf.tool.x() > 0.0025 - p.slide.seam_zone + 1e-4) {
      fastest_near_side = std::max(fastest_near_side, -c.out.twist[axis::vx]);
    }
    return c.before != GraspPhase::right_nail;
  });
  EXPECT_EQ(grasp.phase(), GraspPhase::right_nail) << grasp.failure();
  EXPECT_TRUE(shelf.in_left_gap());
  EXPECT_GT(fastest_near_side, 0.0);
  EXPECT_LE(fastest_near_side, p.slide.seam_speed + 1e-9);
}

TEST(BookGraspTest, ANailHeldInASeamNarrowerThanItWedgesTheBooksApart) {
  // a 0.2 mm seam beside a proud neighbour: the slide stops on the neighbour's side and the
  // push rises, a little at a time, until the books part at 3 N
  FakeShelf shelf = narrow_left_gap(0.0002);
  shelf.part_force = 3.0;
  // the jaws open from where they are: the fake's parted seam is only a hair wider than the nail
  GraspParameters p;
  p.right_nail.pre_open_margin = 0.03;
  BookGrasp grasp(p, shelf.right - shelf.left, 0.015);
  double hardest_push = 0.0, previous_push = 0.0, steepest_rise = 0.0;
  drive(grasp, shelf, [&](const Cycle& c) {
    if (c.before == GraspPhase::left_nail) {
      const double push = -c.in.force.z();
      hardest_push = std::max(hardest_push, push);
      steepest_rise = std::max(steepest_rise, push - previous_push);
      previous_push = push;
    }
    return c.before != GraspPhase::close;
  });
  EXPECT_EQ(grasp.phase(), GraspPhase::close) << grasp.failure();
  const auto wedged = std::find_if(grasp.events().begin(), grasp.events().end(),
                                   [](const GraspEvent& e) { return e.note == "the wedge parted the books"; });
  EXPECT_NE(wedged, grasp.events().end());
  EXPECT_TRUE(shelf.in_left_gap());
  EXPECT_LT(hardest_push, 3.0 + 0.5);
}

TEST(BookGraspTest, ABookThatSlidesBackUnderTheWedgeStopsTheGraspSoon) {
  // the seam never parts, and the book slides back at 2.4 N: the wedge goes in with its push
  // still up, which is not the books parting
  FakeShelf shelf = narrow_left_gap(0.0002);
  shelf.part_force = 50.0;
  shelf.slide_back_force = 2.4;
  GraspParameters p;
  p.right_nail.pre_open_margin = 0.03;
  BookGrasp grasp(p, shelf.right - shelf.left, 0.015);
  run(grasp, shelf);
  EXPECT_EQ(grasp.phase(), GraspPhase::failed);
  EXPECT_NE(grasp.failure().find("slides back under the wedge"), std::string::npos) << grasp.failure();
  EXPECT_EQ(grasp.failure_code(), GraspFailure::book_slides_back);
  EXPECT_LT(shelf.spine_moved, p.wedge.depth + p.wedge.give_way + 0.001);
  EXPECT_FALSE(std::any_of(grasp.events().begin(), grasp.events().end(),
                           [](const GraspEvent& e) { return e.note == "the wedge parted the books"; }));
}

TEST(BookGraspTest, ALeftNailThatDropsOntoARecessedNeighbourGoesBackToTheSeamAndWedges) {
  // a 0.2 mm seam beside a neighbour standing 1.5 mm behind the book: the nail drops off the
  // spine onto the neighbour, goes back right until the book's side holds it, and the wedge
  // parts the books there (a slide that went on along the neighbour found no gap)
  FakeShelf shelf = seam_beside_recess(0.0015);
  GraspParameters p;
  p.right_nail.pre_open_margin = 0.03;  // as in the other seam tests: the parted seam is a hair wider than the nail
  BookGrasp grasp(p, shelf.right - shelf.left, 0.015);
  // the left nail's steps, in the order taken
  std::vector<std::size_t> steps;
  drive(grasp, shelf, [&](const Cycle&) {
    const std::size_t step = grasp.left_nail_step().index();
    if (grasp.phase() == GraspPhase::left_nail && (steps.empty() || steps.back() != step)) steps.push_back(step);
    return true;
  });
  const std::size_t slide = 0, back_to_side = 1, wedge = 3;
  EXPECT_EQ(steps, (std::vector<std::size_t>{slide, back_to_side, wedge}));
  EXPECT_TRUE(std::holds_alternative<grasp_steps::Wedge>(grasp.left_nail_step()));
  EXPECT_TRUE(std::get<grasp_steps::Wedge>(grasp.left_nail_step()).parted);
  EXPECT_TRUE(noted(grasp, "on a neighbour")) << grasp.failure();
  EXPECT_TRUE(noted(grasp, "at the book's side"));
  EXPECT_TRUE(noted(grasp, "the wedge parted the books"));
  EXPECT_EQ(grasp.phase(), GraspPhase::done) << grasp.failure();
}

TEST(BookGraspTest, WithNoGapTheLeftNailGoesBackToTheSeamBesideAFlushNeighbourAndWedges) {
  // a 0.2 mm seam beside a neighbour standing back by less than the recess step: the nail
  // drops off the spine and is blocked again barely deeper, and the slide goes on along the
  // neighbour to its bound. There is no gap: the seam was where the push first dipped, and
  // the nail goes back there, until the book's side holds it, and wedges
  // (the fake's nail sinks 0.3 mm into a spine it presses: a recess of half as much again is
  // the least it tells apart)
  FakeShelf shelf = seam_beside_recess(0.0009);
  GraspParameters p;
  p.right_nail.pre_open_margin = 0.03;  // as in the other seam tests: the parted seam is a hair wider than the nail
  p.push.recess_step = 0.0015;
  BookGrasp grasp(p, shelf.right - shelf.left, 0.015);
  // where the wedge starts: the left nail's right face against the book's side
  std::optional<double> wedge_face;
  drive(grasp, shelf, [&](const Cycle&) {
    if (!wedge_face && !grasp.events().empty() && grasp.events().back().note.rfind("at the book's side", 0) == 0) {
      wedge_face = shelf.left_nail_right();
    }
    return true;
  });
  ASSERT_TRUE(wedge_face) << grasp.failure();
  EXPECT_NEAR(*wedge_face, shelf.left, 0.0003);
  EXPECT_TRUE(noted(grasp, "back to the first dip")) << grasp.failure();
  EXPECT_TRUE(noted(grasp, "at the book's side"));
  EXPECT_TRUE(noted(grasp, "the wedge parted the books"));
  EXPECT_EQ(grasp.phase(), GraspPhase::done) << grasp.failure();
  // without the book's widths nothing says where its side may be: no dip is kept, and the
  // slide ends at its bound
  FakeShelf unknown = seam_beside_recess(0.0009);
  BookGrasp blind(p);
  run(blind, unknown);
  EXPECT_FALSE(noted(blind, "back to the first dip"));
  EXPECT_EQ(blind.phase(), GraspPhase::failed);
  EXPECT_EQ(blind.failure_code(), GraspFailure::no_gap);
}

TEST(BookGraspTest, ARightNailsPushFallingWellShortOfTheBooksSideIsNoDropOffItsEdge) {
  // the book gives way 0.5 mm under the right nail's first touch, 2 mm inside its right side:
  // taken for the spine's edge, the nail met the spine again deeper, read it as a neighbour
  // standing back, closed onto "the book's side" and wedged on its own spine
  FakeShelf shelf = book_of_width(0.035);
  shelf.right_touch_yield = 0.0005;
  const GraspParameters p;
  BookGrasp grasp(p, shelf.right - shelf.left);
  run(grasp, shelf);
  EXPECT_EQ(grasp.phase(), GraspPhase::done) << grasp.failure();
  EXPECT_FALSE(noted(grasp, "behind the spine: back to the book's side and wedging"));
}

TEST(BookGraspTest, WhereARecessedRightNeighbourDoesNotPartTheNailsGripTheSideItLeavesBare) {
  // a 0.2 mm right seam beside a neighbour standing 2 mm back, which does not part: the right
  // nail drops off the spine's edge, meets the neighbour, closes back onto the book's side and
  // wedges; when the wedge times out, the nails grip the book by the bare 2 mm of its side
  FakeShelf shelf = narrow_right_seam();
  shelf.right_recess = 0.002;
  const GraspParameters p;
  BookGrasp grasp(p, shelf.right - shelf.left);
  run(grasp, shelf);
  EXPECT_EQ(grasp.phase(), GraspPhase::done) << grasp.failure();
  EXPECT_TRUE(noted(grasp, "behind the spine: back to the book's side and wedging"));
  EXPECT_TRUE(noted(grasp, "the nails grip the book by the"));
  EXPECT_NEAR(grasp.held_width(), shelf.right - shelf.left, 1e-6);
  EXPECT_GT(shelf.book_z, 0.05);

  // standing back by less than the least strip, the neighbour leaves too little to grip by:
  // the wedge that does not part ends the grasp
  FakeShelf shallow = narrow_right_seam();
  shallow.right_recess = 0.0006;
  BookGrasp too_little(p, shallow.right - shallow.left);
  run(too_little, shallow);
  EXPECT_TRUE(noted(too_little, "behind the spine: back to the book's side and wedging"));
  EXPECT_EQ(too_little.phase(), GraspPhase::failed);
  EXPECT_NE(too_little.failure().find("the recessed neighbour leaves only"), std::string::npos) << too_little.failure();
  EXPECT_EQ(too_little.failure_code(), GraspFailure::books_do_not_part);

  // a seam beside a neighbour level with the book leaves no side bare: the nail wedges there
  // past the book's side, and the wedge that does not part ends the grasp
  FakeShelf level = narrow_right_seam();
  BookGrasp flush(p, level.right - level.left);
  run(flush, level);
  EXPECT_TRUE(noted(flush, "past the book's right side"));
  EXPECT_EQ(flush.phase(), GraspPhase::failed);
  EXPECT_NE(flush.failure().find("no gap at the right of the book: the books do not part"), std::string::npos)
      << flush.failure();
  EXPECT_EQ(flush.failure_code(), GraspFailure::books_do_not_part);
  EXPECT_FALSE(noted(flush, "the nails grip the book by the"));
}

TEST(BookGraspTest, BooksThatDoNotPartEndTheGraspBeforeTheWedgeForceIsExceeded) {
  FakeShelf shelf = narrow_left_gap(0.0002);
  shelf.part_force = 100.0;
  const GraspParameters p;
  BookGrasp grasp(p, shelf.right - shelf.left, 0.015);
  double hardest_push = 0.0;
  drive(grasp, shelf, [&](const Cycle& c) {
    hardest_push = std::max(hardest_push, -c.in.force.z());
    return true;
  });
  EXPECT_EQ(grasp.phase(), GraspPhase::failed);
  EXPECT_NE(grasp.failure().find("the books do not part"), std::string::npos) << grasp.failure();
  EXPECT_EQ(grasp.failure_code(), GraspFailure::books_do_not_part);
  EXPECT_TRUE(visited(grasp, GraspPhase::retreat));
  EXPECT_LT(hardest_push, p.wedge.max_force + 0.5);
}

TEST(BookGraspTest, TheLeftNailsDragIsNotTakenForTheRightNailsPush) {
  // squeezed in its gap, the left nail drags 0.6 N, above the blocked force: counted as the
  // right nail's push it opened the jaws before the right nail reached the spine, and on
  FakeShelf shelf = book_of_width(0.035);
  shelf.left_drag = 0.6;
  GraspParameters p;
  p.right_nail.pre_open_margin = 0.03;  // no opening toward the recorded width: only the drag could open
  BookGrasp grasp(p, shelf.right - shelf.left);
  double width_before_spine = 1.0;
  drive(grasp, shelf, [&](const Cycle& c) {
    if (c.before == GraspPhase::right_nail && shelf.tool.z() < shelf.spine - 0.003) width_before_spine = shelf.width;
    return c.before != GraspPhase::close;
  });
  EXPECT_EQ(grasp.phase(), GraspPhase::close) << grasp.failure();
  EXPECT_TRUE(shelf.in_right_gap());
  EXPECT_NEAR(width_before_spine, 0.01, 1e-6);
}

TEST(BookGraspTest, TheJawsOpenTowardTheRecordedWidthBeforeTheRightNailTouches) {
  // a 35 mm book: short of the spine the jaws open to 3 mm under its width, the tool following
  // half the opening, so the left nail stays in its gap and the right one lands by the side
  FakeShelf shelf = book_of_width(0.035);
  const GraspParameters p;
  BookGrasp grasp(p, shelf.right - shelf.left);
  double width_at_spine = 0.0;  // as the right nail comes within the contact zone of the spine
  bool left_nail_stayed = true;
  drive(grasp, shelf, [&](const Cycle& c) {
    if (c.before == GraspPhase::right_nail) {
      left_nail_stayed = left_nail_stayed && shelf.in_left_gap();
      if (shelf.tool.z() < shelf.spine - p.push.contact_zone) width_at_spine = shelf.width;
    }
    return c.before != GraspPhase::close;
  });
  EXPECT_EQ(grasp.phase(), GraspPhase::close) << grasp.failure();
  EXPECT_TRUE(left_nail_stayed);
  // 22 mm of travel from the left nail's gap to the right spine open most of the 22 mm
  EXPECT_GT(width_at_spine, 0.025);
  EXPECT_LE(width_at_spine, 0.035 - p.right_nail.pre_open_margin + 1e-6);
  EXPECT_TRUE(shelf.in_right_gap());
}

TEST(BookGraspTest, ALeaningBooksJawsOpenPastItsRightSideBeforeTheRightNailReachesTheSpine) {
  // the tool rolled 7 degrees at the reach's end: the book leans, and opening against its spine
  // would drag it upright; the right nail goes straight past its side into the gap
  for (const double roll : {0.0, 0.12}) {
    FakeShelf shelf = book_of_width(0.035);
    const GraspParameters p;
    BookGrasp grasp(p, shelf.right - shelf.left);
    std::optional<double> width_at_spine;  // as the right nail's tip reaches the spines' depth
    bool right_nail_pressed_spine = false;
    for (double t = 0.0; t < 60.0 && !grasp.finished() && grasp.phase() != GraspPhase::close; t += kCycle) {
      GraspInputs in = shelf.inputs(t);
      in.vision_converged = true;
      in.roll = roll;
      const GraspPhase before = grasp.phase();
      const GraspOutput out = grasp.step(in);
      if (before == GraspPhase::right_nail) {
        if (!width_at_spine && shelf.tool.z() >= shelf.spine) width_at_spine = shelf.width;
        right_nail_pressed_spine = right_nail_pressed_spine || (shelf.tool.z() > shelf.spine && !shelf.in_right_gap());
      }
      shelf.apply(out, kCycle);
    }
    EXPECT_EQ(grasp.phase(), GraspPhase::close) << "roll " << roll << ": " << grasp.failure();
    ASSERT_TRUE(width_at_spine);
    if (roll == 0.0) {
      EXPECT_LE(*width_at_spine, 0.035 - p.right_nail.pre_open_margin + 1e-6);
      EXPECT_TRUE(right_nail_pressed_spine);
    } else {
      EXPECT_GE(*width_at_spine, 0.035 + p.right_nail.lean_clearance - 0.0005);
      EXPECT_FALSE(right_nail_pressed_spine);
    }
  }
}

TEST(BookGraspTest, LevellingTurnsAboutTheToolsOwnXAndKeepsItsRoll) {
  const BookGrasp grasp;
  GraspInputs in;
  in.pitch = 0.3;
  in.roll = 0.12;  // rolled for a book leaning 7 degrees
  Twist twist = Twist::Zero();
  grasp.level(in, twist);
  const Eigen::Vector3d w = twist.tail<3>();
  ASSERT_GT(w.norm(), 0.0);
  EXPECT_NEAR(w.normalized().dot(Eigen::Vector3d(std::cos(in.roll), std::sin(in.roll), 0.0)), 1.0, 1e-12);
  EXPECT_EQ(w.z(), 0.0);
  // about the long nail's tip: the tip itself does not move
  const Eigen::Vector3d down(-std::sin(in.roll), std::cos(in.roll), 0.0);
  const Eigen::Vector3d axis = std::sin(in.pitch) * down + std::cos(in.pitch) * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d tip_velocity = twist.head<3>() + w.cross(grasp.parameters().gripper.left_nail_lead * axis);
  EXPECT_NEAR(tip_velocity.norm(), 0.0, 1e-12);
}

TEST(BookGraspTest, TheRightNailWaitsShortOfTheSpineWhileTheJawsStillOpenFast) {
  // a 70 mm book: opening 60 mm at open_speed takes longer than the tool's 25 mm to the spine.
  // The right nail must not meet the spine while the jaws still sweep (on a real spine the
  // knock and the sweep read as a seam's hold)
  FakeShelf shelf = book_of_width(0.070);
  const GraspParameters p;
  BookGrasp grasp(p, shelf.right - shelf.left);
  std::optional<double> width_at_touch, rate_at_touch;
  drive(grasp, shelf, [&](const Cycle& c) {
    if (c.before == GraspPhase::right_nail && !width_at_touch && shelf.tool.z() > shelf.spine) {
      width_at_touch = shelf.width;
      rate_at_touch = shelf.width_rate;
    }
    return c.before != GraspPhase::close;
  });
  EXPECT_EQ(grasp.phase(), GraspPhase::close) << grasp.failure();
  ASSERT_TRUE(width_at_touch.has_value());
  EXPECT_GE(*width_at_touch, 0.070 - p.right_nail.pre_open_margin - 0.0005);
  EXPECT_LE(*rate_at_touch, p.slide.seam_speed + 1e-9);
  EXPECT_TRUE(shelf.in_right_gap());
}

TEST(BookGraspTest, ARightNailBlockedPastTheBooksSideWedgesThere) {
  // a 0.2 mm right gap whose neighbour gives way: past the book's recorded right side the
  // nail is on the seam, not on the spine, and it wedges there instead of opening on to the
  // width bound and pushing the neighbour along
  FakeShelf shelf = narrow_right_seam();
  shelf.right_part_force = 3.0;
  const GraspParameters p;
  BookGrasp grasp(p, shelf.right - shelf.left);
  double widest = 0.0;
  drive(grasp, shelf, [&](const Cycle& c) {
    widest = std::max(widest, shelf.width);
    return c.before != GraspPhase::close;
  });
  EXPECT_EQ(grasp.phase(), GraspPhase::close) << grasp.failure();
  EXPECT_LE(widest, 0.035 + p.right_nail.past_side_margin + 0.0005);
  EXPECT_TRUE(std::any_of(grasp.events().begin(), grasp.events().end(), [](const GraspEvent& e) {
    return e.note.find("past the book's right side") != std::string::npos;
  }));
}

TEST(BookGraspTest, ASeenWidthWidensTheRightSidesZonesByItsUncertainty) {
  // the spine seen 1.1 mm narrower than it is: still blocked on its own spine 1 mm past where
  // the seen width puts its right side, the nail took the spine for a seam and wedged there
  const double seen = 0.035 - 0.0011;
  FakeShelf exact = book_of_width(0.035);
  BookGrasp unaware(GraspParameters{}, seen);
  run(unaware, exact);
  EXPECT_TRUE(noted(unaware, "past the book's right side")) << unaware.failure();
  // told the width may be 1.1 mm off, it opens on to the gap
  FakeShelf shelf = book_of_width(0.035);
  BookGrasp grasp(GraspParameters{}, seen, std::nullopt, 0.0011);
  run(grasp, shelf);
  EXPECT_EQ(grasp.phase(), GraspPhase::done) << grasp.failure();
  EXPECT_FALSE(noted(grasp, "past the book's right side"));
  EXPECT_THROW(BookGrasp(GraspParameters{}, seen, std::nullopt, -0.001), InputError);
}

TEST(BookGraspTest, WaitsForTheVisualServoBeforeInserting) {
  FakeShelf shelf;
  shelf.tool = {0.01, 0.0, -0.05};
  BookGrasp grasp;
  run(grasp, shelf, false, 8.0);
  EXPECT_EQ(grasp.phase(), GraspPhase::reach);
  ASSERT_TRUE(grasp.contact_time());
  // held at the desired push, not pressing on
  EXPECT_NEAR(-shelf.inputs(8.0).force.z(), GraspParameters{}.push.law.desired_force, 0.05);
}

TEST(BookGraspTest, TheReachWaitsStillUntilAFrameHasTheTarget) {
  FakeShelf shelf;
  shelf.tool = {0.01, 0.0, -0.05};
  BookGrasp grasp;
  for (double t = 0.0; t < 0.1; t += kCycle) {
    GraspInputs in = shelf.inputs(t);
    in.awaiting_target = true;
    const GraspOutput out = grasp.step(in);
    EXPECT_EQ(out.twist, Twist::Zero());
    EXPECT_TRUE(out.wants_vision);
    shelf.apply(out, kCycle);
  }
  EXPECT_EQ(grasp.phase(), GraspPhase::reach);
  // the target found, it goes on toward the books
  GraspInputs in = shelf.inputs(0.1);
  EXPECT_GT(grasp.step(in).twist[axis::vz], 0.0);
}

TEST(BookGraspTest, FailsAndRetreatsWhenThereIsNoGap) {
  FakeShelf shelf;
  shelf.gap = 0.0002;  // thinner than the nail
  shelf.tool = {0.0035 + 0.005 + 0.0015, 0.0, -0.05};
  BookGrasp grasp;
  EXPECT_EQ(run(grasp, shelf), GraspPhase::failed);
  EXPECT_NE(grasp.failure().find("no gap"), std::string::npos) << grasp.failure();
  EXPECT_EQ(grasp.failure_code(), GraspFailure::no_gap);
  EXPECT_TRUE(visited(grasp, GraspPhase::retreat));
  EXPECT_LT(shelf.tool.z(), *grasp.contact_depth());
}

TEST(BookGraspTest, RefusesABookTooHeavyToHold) {
  FakeShelf shelf;
  shelf.book_weight = 50.0;
  shelf.tool = {0.0035 + 0.005 + 0.0015, 0.0, -0.05};
  BookGrasp grasp;
  EXPECT_EQ(run(grasp, shelf), GraspPhase::failed);
  EXPECT_TRUE(grasp.refused());
  EXPECT_EQ(grasp.failure_code(), GraspFailure::refused_too_heavy);
  EXPECT_NE(grasp.failure().find("weighs more"), std::string::npos) << grasp.failure();
}

TEST(BookGraspTest, ABookWeighedHeavierThanTheGripHoldsIsPutBackAndRefused) {
  FakeShelf shelf;
  shelf.book_weight = 33.0;  // N: 3.36 kg, under the payload stop (35 N), over the 3.21 kg the grip holds
  shelf.tool = {0.0035 + 0.005 + 0.0015, 0.0, -0.05};
  BookGrasp grasp;
  EXPECT_EQ(run(grasp, shelf), GraspPhase::failed);
  EXPECT_TRUE(grasp.refused());
  EXPECT_EQ(grasp.failure_code(), GraspFailure::refused_too_heavy);
  EXPECT_TRUE(visited(grasp, GraspPhase::put_back));
  ASSERT_TRUE(grasp.weighed_mass());
  EXPECT_NEAR(*grasp.weighed_mass(), 33.0 / 9.81, 0.01);
  EXPECT_NE(grasp.failure().find("weighs 3.36 kg on the wrist sensor"), std::string::npos) << grasp.failure();
  EXPECT_NE(grasp.failure().find("put back"), std::string::npos) << grasp.failure();
  // back where it stood, and let go
  EXPECT_NEAR(shelf.book_z, 0.0, 0.003);
  EXPECT_FALSE(shelf.held);
}

TEST(BookGraspTest, ABookWithinTheGripIsWeighedAndDrawnOut) {
  FakeShelf shelf;
  shelf.tool = {0.0035 + 0.005 + 0.0015, 0.0, -0.05};
  BookGrasp grasp;
  EXPECT_EQ(run(grasp, shelf), GraspPhase::done);
  ASSERT_TRUE(grasp.weighed_mass());
  EXPECT_NEAR(*grasp.weighed_mass(), 3.0 / 9.81, 0.01);
  EXPECT_TRUE(noted(grasp, "holding the book, weighed 0.31 kg"));
  EXPECT_FALSE(visited(grasp, GraspPhase::put_back));
}

TEST(BookGraspTest, AbortsOnExcessiveForce) {
  BookGrasp grasp;
  GraspInputs in;
  in.force = {0.0, 0.0, -60.0};
  grasp.step(in);
  EXPECT_EQ(grasp.phase(), GraspPhase::retreat);
  EXPECT_NE(grasp.failure().find("force limit"), std::string::npos);
  EXPECT_EQ(grasp.failure_code(), GraspFailure::force_limit);
  EXPECT_FALSE(grasp.refused());
  grasp.abort(GraspFailure::joint_limit, "again", 0.1);  // an abort during the retreat ends it
  EXPECT_EQ(grasp.phase(), GraspPhase::failed);
  EXPECT_NE(grasp.failure().find("force limit"), std::string::npos);  // the first reason stays
  EXPECT_EQ(grasp.failure_code(), GraspFailure::force_limit);         // and its code
}

TEST(BookGraspTest, AbortsOnExcessiveTorqueWithTheCarryingLimitOnceLifted) {
  BookGrasp grasp;
  GraspInputs in;
  in.torque = {5.0, 0.0, 0.0};  // above the 4 N m in contact
  grasp.step(in);
  EXPECT_EQ(grasp.phase(), GraspPhase::retreat);
  EXPECT_EQ(grasp.failure_code(), GraspFailure::torque_limit);
  EXPECT_NE(grasp.failure().find("torque limit"), std::string::npos) << grasp.failure();
}

TEST(BookGraspTest, AnAbortFromOutsideCarriesItsCode) {
  BookGrasp grasp;
  grasp.step(GraspInputs{});
  grasp.abort(GraspFailure::device_error, "device error: arm failed to read", 0.002);
  EXPECT_EQ(grasp.phase(), GraspPhase::retreat);
  EXPECT_EQ(grasp.failure_code(), GraspFailure::device_error);
  EXPECT_EQ(grasp.failure(), "device error: arm failed to read");
  EXPECT_EQ(grasp.events().back().note, "device error: arm failed to read");
}

TEST(BookGraspTest, ABookWiderThanTheJawsOpenEndsTheGrasp) {
  FakeShelf shelf = book_of_width(0.12);  // no recorded width: nothing refused it before
  BookGrasp grasp;
  run(grasp, shelf);
  EXPECT_EQ(grasp.phase(), GraspPhase::failed);
  EXPECT_EQ(grasp.failure_code(), GraspFailure::wider_than_jaws);
  EXPECT_EQ(grasp.failure(), "the book is wider than the gripper opens");
}

TEST(BookGraspTest, NailsThatCloseOnNothingOrOnMoreThanTheBookEndTheGrasp) {
  // the book is gone once the nails are in: they close on nothing
  FakeShelf shelf = book_of_width(0.035);
  BookGrasp grasp(GraspParameters{}, 0.035);
  drive(grasp, shelf, [&](const Cycle& c) {
    if (c.before == GraspPhase::close) {
      shelf.left = shelf.right = shelf.tool.x();
      shelf.gap = 0.06;
      shelf.right_gap = 0.06;
    }
    return true;
  });
  EXPECT_EQ(grasp.phase(), GraspPhase::failed);
  EXPECT_EQ(grasp.failure_code(), GraspFailure::closed_on_nothing);
  EXPECT_EQ(grasp.failure(), "the nails closed on nothing");

  // the nails took in a neighbour as well: 10 mm more than the book's recorded width
  FakeShelf two_books = book_of_width(0.035);
  BookGrasp more(GraspParameters{}, 0.035);
  bool widened = false;
  drive(more, two_books, [&](const Cycle& c) {
    if (c.before == GraspPhase::close && !widened) {
      two_books.right += 0.01;
      two_books.width += 0.01;
      widened = true;
    }
    return true;
  });
  EXPECT_EQ(more.phase(), GraspPhase::failed);
  EXPECT_EQ(more.failure_code(), GraspFailure::holds_more_than_book);
  EXPECT_NE(more.failure().find("the nails hold more than the book"), std::string::npos) << more.failure();
}

TEST(BookGraspTest, TimesOutAPhaseThatNeverEnds) {
  BookGrasp grasp;
  GraspInputs in;
  for (double t = 0.0; t < 13.0; t += 0.01) {
    in.time = t;
    grasp.step(in);  // nothing ever touches: the reach never ends
  }
  EXPECT_NE(grasp.failure().find("timeout in reach"), std::string::npos) << grasp.failure();
  EXPECT_EQ(grasp.failure_code(), GraspFailure::phase_timeout);
}

TEST(BookGraspTest, RejectsParametersThatCannotWork) {
  GraspParameters p;
  p.push.free_force = 1.0;  // above blocked_force
  EXPECT_THROW(BookGrasp{p}, InputError);
  p = {};
  p.push.both_nails_depth = 0.01;  // before the left nail's
  EXPECT_THROW(BookGrasp{p}, InputError);
  p = {};
  p.right_nail.drop_zone = -0.001;
  EXPECT_THROW(BookGrasp{p}, InputError);
  p = {};
  p.slide.first_dip_skip = -0.001;
  EXPECT_THROW(BookGrasp{p}, InputError);
  p = {};
  p.right_nail.min_bare_strip = 0.0;  // the book held by no depth of its side
  EXPECT_THROW(BookGrasp{p}, InputError);
  p = {};
  p.extraction.lift_speed = 0.0;
  EXPECT_THROW(BookGrasp{p}, InputError);
}

}  // namespace
}  // namespace librarian::controllers
