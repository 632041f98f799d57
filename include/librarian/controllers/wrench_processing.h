#pragma once
/// @file
/// The wrist force/torque sensor's reading processed as the JR3's is on the real robot:
/// tare, gravity and inertia compensation of the tool and of a held book, low-pass filter.
///
/// Frames: the sensor frame is the sensor's tool face (site `ft_frame` in the MJCF), z along
/// the tool's approach direction; poses and accelerations are given in the arm's base frame,
/// which stands level (gravity along its -z).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "librarian/controllers/low_pass_filter.h"
#include "librarian/hal/force_torque_sensor.h"

namespace librarian::controllers {

/// A rigid load hanging below the sensor: the tool, or a held book.
struct RigidLoad {
  double mass = 0.0;                                         ///< kg
  Eigen::Vector3d center_of_mass = Eigen::Vector3d::Zero();  ///< in the sensor frame (m)
};

/// Two loads carried together: their total mass at their common centre of mass.
RigidLoad combine(const RigidLoad& a, const RigidLoad& b);

/// The librarian robot's gripper as the wrist sensor carries it, from models/librarian_robot.xml
/// (body `gripper_base` and its subtree, in the frame of site `ft_frame`, which sits at the
/// body's origin): the palm, 0.8 kg at (0, 0, 0.03) m, and two fingers, 0.08 kg each at
/// (-/+(opening/2 + 0.002), 0, 0.10) m. The fingers move symmetrically, so the centre of mass
/// does not depend on the opening: 0.96 kg at (0, 0, 0.041667) m.
RigidLoad librarian_tool_load();

/// Which wrench the raw reading is.
enum class ReadingConvention {
  /// The wrench the sensor exerts on what hangs below it, the tool side: at rest it holds the
  /// tool up, so it reads the tool's weight upward. MuJoCo's `force` and `torque` sensors read
  /// this way (the interaction on the site's body from its parent); the sim backend passes
  /// them through unchanged.
  sensor_on_tool,
  /// The wrench the tool exerts on the sensor: the tool's weight reads downward.
  tool_on_sensor,
};

struct WrenchProcessingOptions {
  RigidLoad tool;                  ///< what hangs below the sensor when nothing is held
  double cutoff_frequency = 15.0;  ///< Hz, of the low-pass filter (second-order Butterworth)
  double sample_period = 0.002;    ///< s (the 500 Hz control loop)
  Eigen::Vector3d gravity{
      0, 0, -9.81};  ///< m/s^2 in the frame poses are given in (the arm's base frame; the base stands level)
  ReadingConvention convention = ReadingConvention::sensor_on_tool;  ///< of the raw reading
};

/// The wrench the environment applies on the tool, in the sensor frame (torque about the
/// sensor origin): the raw reading less its tare offset, less the weight and inertia of the
/// tool and of any held payload, low-pass filtered (each of the six axes on its own).
///
/// Compensation treats the load as a point mass: the force m (a - g) and its moment c x m (a - g)
/// about the sensor origin, with `a` the acceleration of the sensor origin. The angular terms
/// (alpha x c and omega x (omega x c) in the centre of mass's acceleration, and the load's
/// rotational inertia in the torque) are neglected: at the arm's speeds (up to 2 pi rad/s at
/// the wrist, a few rad/s^2 in practice) and a centre of mass 4-10 cm from the sensor they
/// are well under the filter's noise for the slow, guarded motions that need the force.
class WrenchProcessor {
 public:
  /// @throws InputError on bad options: a non-positive or non-finite period, a cutoff not
  /// below the Nyquist frequency, a negative or non-finite mass, a non-finite gravity.
  explicit WrenchProcessor(WrenchProcessingOptions options);

  /// Tare: the sensor's offset is the mean of `samples` (taken at rest, no contact) less the
  /// expected gravity wrench, at orientation `base_R_sensor`, of the tool and of the payload
  /// currently set (nothing, normally). Resets the filter to zero.
  /// @throws InputError on an empty sample set.
  void tare(const std::vector<hal::Wrench>& samples, const Eigen::Matrix3d& base_R_sensor);
  bool tared() const { return tared_; }
  /// The offset the last tare found (zero before), in the raw reading's convention.
  const hal::Wrench& offset() const { return offset_; }

  /// A held book, added to the tool's load. @throws InputError on a negative or non-finite mass.
  void set_payload(const RigidLoad& payload);
  void clear_payload();
  const RigidLoad& payload() const { return payload_; }
  /// The tool and the payload together.
  RigidLoad load() const;

  /// One cycle: the raw reading, the sensor's pose in the base frame and the linear
  /// acceleration of the sensor origin in the base frame (m/s^2; see the class comment for
  /// the angular terms). Returns the filtered contact wrench, stamped as `raw`. Does not
  /// throw; before a tare the offset is zero. A non-finite input leaves the filter as it was
  /// and returns the previous result.
  hal::Wrench update(const hal::Wrench& raw, const Eigen::Isometry3d& base_T_sensor,
                     const Eigen::Vector3d& acceleration);
  /// Last update()'s result (zero before the first).
  const hal::Wrench& contact() const { return contact_; }

  /// The wrench a load reads at rest or accelerating, without contact and without offset,
  /// in the raw reading's convention (what the sensor would report for it alone).
  hal::Wrench expected_reading(const RigidLoad& load, const Eigen::Matrix3d& base_R_sensor,
                               const Eigen::Vector3d& acceleration) const;

  const WrenchProcessingOptions& options() const { return options_; }

 private:
  void reset_filter();

  WrenchProcessingOptions options_;
  RigidLoad payload_;
  hal::Wrench offset_;
  hal::Wrench contact_;
  bool tared_ = false;
  std::array<LowPassFilter, 6> filters_;
};

/// Estimates a held load's mass and centre of mass from static readings taken at several
/// orientations (least squares), or its mass only from one orientation: one orientation does
/// not see where the centre of mass lies along gravity, so the result is then the point of
/// that vertical line closest to the sensor origin. Returns the load relative to the
/// already-compensated state, i.e. from contact wrenches (WrenchProcessor::update()'s results,
/// without the payload set) measured at rest after the book was grasped and lifted clear: a
/// held load reads as a contact, its weight (m g, c x m g) with g the gravity in the sensor
/// frame. Its result is what WrenchProcessor::set_payload() takes. A negative mass estimate
/// (noise on an empty hold) is returned as zero.
/// @throws InputError when the sample and orientation counts differ or are zero, or the
/// gravity is zero.
RigidLoad estimate_payload(const std::vector<hal::Wrench>& contact_samples,
                           const std::vector<Eigen::Matrix3d>& base_R_sensor, const Eigen::Vector3d& gravity);

}  // namespace librarian::controllers
