#include "librarian/sim/book_sleep.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <memory>

#include <string>

#include "librarian/common/error.h"
#include "librarian/scene/mjcf_writer.h"
#include "librarian/sim/model.h"

namespace librarian::sim {
namespace {

// a board with three books on it, 0.2 mm between a and b and 50 mm between b and c, and a
// pusher on a slide 10 mm left of a. `marks` is the books' user attributes (sleeper number,
// starts awake), "" for none
std::string shelf_mjcf(const std::string& a, const std::string& b, const std::string& c, double c_lift = 0.0) {
  const auto book = [](const char* name, double x, double z, const std::string& user) {
    return std::string("<body name=\"") + name + "\" pos=\"" + std::to_string(x) + " 0 " + std::to_string(z) + "\"" +
           (user.empty() ? "" : " user=\"" + user + "\"") +
           "><freejoint/><geom type=\"box\" size=\"0.01 0.05 0.1\" mass=\"0.5\" friction=\"0.5\"/></body>";
  };
  return "<mujoco><size nuser_body=\"2\" nuserdata=\"4\"/><worldbody>"
         "<geom name=\"floor\" type=\"plane\" size=\"1 1 0.1\"/>"
         "<body name=\"board\" pos=\"0 0 0.1\"><geom type=\"box\" size=\"0.5 0.1 0.01\"/></body>"
         "<body name=\"pusher\" pos=\"-0.03 0 0.2\"><joint name=\"push\" type=\"slide\" axis=\"1 0 0\"/>"
         "<geom type=\"box\" size=\"0.01 0.04 0.04\" mass=\"20\"/></body>" +
         book("a", 0.0, 0.21, a) + book("b", 0.0202, 0.21, b) + book("c", 0.0902, 0.21 + c_lift, c) +
         "</worldbody></mujoco>";
}

class BookSleepTest : public ::testing::Test {
 protected:
  void load(const std::string& mjcf) {
    model_ = Model::from_xml("shelf.xml", mjcf, {}, "shelf");
    data_ = std::make_unique<Data>(model_);
    sleep_ = std::make_unique<BookSleep>(model_->get());
    sleep_->reset(data_->get());
    mj_forward(model_->get(), data_->get());
  }
  // the pusher driven at `speed` (m/s) for `duration` (s), the sleepers kept after each step
  void run(double speed, double duration) {
    const mjModel* m = model_->get();
    mjData* d = data_->get();
    const int dof = m->jnt_dofadr[model_->id(mjOBJ_JOINT, "push")];
    const double end = d->time + duration;
    while (d->time < end - 1e-9) {
      d->qvel[dof] = speed;
      sleep_->step(d);
    }
    mj_forward(m, d);
  }
  Eigen::Vector3d position(const char* body) const {
    const int b = model_->id(mjOBJ_BODY, body);
    const mjData* d = data_->get();
    return {d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]};
  }
  int active_contacts() const {
    int n = 0;
    for (int i = 0; i < data_->get()->ncon; ++i) n += data_->get()->contact[i].exclude == 0 ? 1 : 0;
    return n;
  }
  bool asleep(const char* body) const { return sleep_->is_asleep(data_->get(), model_->id(mjOBJ_BODY, body)); }

  std::shared_ptr<const Model> model_;
  std::unique_ptr<Data> data_;
  std::unique_ptr<BookSleep> sleep_;
};

TEST_F(BookSleepTest, AsleepBooksStayWhereTheyWereAndTouchNothing) {
  load(shelf_mjcf("1 0", "2 0", "3 0", 0.001));  // c even 1 mm above the board
  ASSERT_TRUE(sleep_->enabled());
  const Eigen::Vector3d c = position("c");
  run(0.0, 1.0);
  EXPECT_EQ(sleep_->asleep_count(data_->get()), 3);
  EXPECT_EQ(active_contacts(), 0);  // not with the board, the floor or each other
  EXPECT_EQ((position("c") - c).norm(), 0.0);
  EXPECT_EQ(data_->warning_count(), 0);
}

TEST_F(BookSleepTest, WithoutSleepersTheBooksSettleOnTheBoard) {
  load(shelf_mjcf("", "", "", 0.001));
  EXPECT_FALSE(sleep_->enabled());
  const Eigen::Vector3d c = position("c");
  run(0.0, 0.5);
  EXPECT_GT(data_->get()->ncon, 0);
  EXPECT_NEAR(position("c").z() - c.z(), -0.0011,
              3e-4);  // and sank into it a little  // c fell its millimetre onto the board
}

TEST_F(BookSleepTest, ATouchWakesABookAndTheBookItPushesButNotOneAcrossAGap) {
  load(shelf_mjcf("1 0", "2 0", "3 0"));
  const Eigen::Vector3d a = position("a"), b = position("b"), c = position("c");
  run(0.02, 0.8);  // 16 mm: 10 mm to a, then a and b on by about 6 mm
  EXPECT_FALSE(asleep("a"));
  EXPECT_FALSE(asleep("b"));
  EXPECT_TRUE(asleep("c"));
  EXPECT_GT(position("a").x() - a.x(), 0.004);
  EXPECT_GT(position("b").x() - b.x(), 0.004);
  EXPECT_EQ((position("c") - c).norm(), 0.0);
  EXPECT_EQ(data_->warning_count(), 0);
}

TEST_F(BookSleepTest, ABookIsHeldWhereAFreeOneComesToRest) {
  load(shelf_mjcf("1 0", "2 0", "3 0"));
  const double sink = sleep_->measure_rest_sink();
  EXPECT_GT(sink, 1e-4);  // MuJoCo's contacts are soft
  EXPECT_LT(sink, 5e-4);
  EXPECT_NEAR(sink, scene::kBookRestSink, 1e-5);  // where asleep and welded books are held
  load(shelf_mjcf("", "1 0", "2 0"));             // a free from the start: where it rests
  run(0.0, 0.5);
  const double rested = position("a").z();
  load(shelf_mjcf("1 0", "2 0", "3 0"));
  EXPECT_NEAR(position("a").z(), rested, 1e-5);  // what creeps on after 0.3 s
  EXPECT_NEAR(position("b").z(), rested, 1e-5);
}

TEST_F(BookSleepTest, ABookThatStartsAwakeFallsWhileTheOthersAreHeld) {
  load(shelf_mjcf("1 0", "2 0", "3 1", 0.001));
  EXPECT_EQ(sleep_->asleep_count(data_->get()), 2);
  const Eigen::Vector3d c = position("c");
  run(0.0, 0.5);
  EXPECT_NEAR(position("c").z() - c.z(), -0.0011, 3e-4);  // and sank into it a little
  EXPECT_TRUE(asleep("a"));
  EXPECT_TRUE(asleep("b"));
}

TEST_F(BookSleepTest, ResetPutsTheBooksBackToSleep) {
  load(shelf_mjcf("1 0", "2 0", "3 0"));
  run(0.02, 0.8);
  ASSERT_EQ(sleep_->asleep_count(data_->get()), 1);
  mj_resetData(model_->get(), data_->get());
  EXPECT_EQ(sleep_->asleep_count(data_->get()), 0);  // not a sleeping run until reset
  sleep_->reset(data_->get());
  EXPECT_EQ(sleep_->asleep_count(data_->get()), 3);
}

TEST_F(BookSleepTest, TheFilterIsMuJoCosOwnForARunThatDoesNotSleep) {
  load(shelf_mjcf("1 0", "2 0", "3 0", 0.0));
  mjData* d = data_->get();
  d->userdata[0] = 0.0;                                                          // not a sleeping run
  d->qpos[model_->get()->jnt_qposadr[model_->id(mjOBJ_JOINT, "push")]] = 0.011;  // the pusher into a
  const auto contacts = [&] {
    mj_forward(model_->get(), d);
    return d->ncon;
  };
  ASSERT_EQ(mjcb_contactfilter, &sleep_contact_filter);
  const int filtered = contacts();
  mjcb_contactfilter = nullptr;
  const int builtin = contacts();
  mjcb_contactfilter = &sleep_contact_filter;
  EXPECT_GT(builtin, 0);
  EXPECT_EQ(filtered, builtin);
}

TEST(BookSleepModelTest, AMarkedBodyThatIsNotFreeIsAnError) {
  const auto model =
      Model::from_xml("bad.xml",
                      "<mujoco><size nuser_body=\"2\" nuserdata=\"2\"/><worldbody><body name=\"x\" user=\"1 0\">"
                      "<joint type=\"slide\"/><geom type=\"box\" size=\"0.1 0.1 0.1\"/></body></worldbody></mujoco>",
                      {}, "bad");
  try {
    BookSleep sleep(model->get());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'x'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace librarian::sim
