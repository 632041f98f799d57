#include "librarian/tasks/stereo_capture.h"

#include "librarian/common/error.h"

namespace librarian::tasks {
namespace {

// grab both, then retrieve both; false at the first failure
bool grab_and_retrieve(hal::Robot& robot, StereoPair& pair) {
  return robot.camera->grab() == hal::ReturnStatus::ok &&
         robot.camera->retrieve(hal::CameraSide::left, pair.left) == hal::ReturnStatus::ok &&
         robot.camera->retrieve(hal::CameraSide::right, pair.right) == hal::ReturnStatus::ok;
}

}  // namespace

StereoPair capture_pair(hal::Robot& robot) {
  StereoPair pair;
  if (!grab_and_retrieve(robot, pair)) throw RuntimeError("the stereo camera failed to grab");
  return pair;
}

StereoPair capture_full_pair(hal::Robot& robot) {
  if (robot.camera->set_readout(hal::Readout::full) != hal::ReturnStatus::ok) {
    throw RuntimeError("the stereo camera refused its full read-out");
  }
  StereoPair pair;
  const bool grabbed = grab_and_retrieve(robot, pair);
  if (robot.camera->set_readout(hal::Readout::decimated) != hal::ReturnStatus::ok || !grabbed) {
    throw RuntimeError("the stereo camera failed to grab at its full read-out");
  }
  return pair;
}

cv::Mat capture_still(hal::Robot& robot, hal::Readout readout, const StereoPair& frame) {
  return readout == hal::Readout::decimated ? frame.left : capture_full_pair(robot).left;
}

}  // namespace librarian::tasks
