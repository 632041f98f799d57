#pragma once
/// @file
/// What a scene file describes: the robot's start, the camera's image size, the furniture and
/// the lights. The procedural bookcases extend it.

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "librarian/library/library_description.h"
#include "librarian/scene/procedural_library.h"

namespace librarian::scene {

/// The simulated stereo camera's imperfections: how far the calibration the robot is given
/// is from the camera that renders, and what the images suffer. The calibration's errors are
/// drawn once from the scene's seed; the noise afresh for every image.
///
/// The pair is rectified, as the MEGA-D head streams it: one focal length and principal
/// point for both, the right camera's principal point off the left's only by the stereo
/// calibration's disparity error. The defaults are those of a calibrated head on an arm: a
/// checkerboard calibration leaves the focal length about 0.3% and the principal point about
/// a pixel off, and the disparity about a tenth of a pixel; a hand-eye calibration leaves the
/// pair's mount about a millimetre and 0.2 degrees off; a CCD at indoor light shows 1.5 grey
/// levels of noise, and a lens focused for 0.3 m blurs by about half a pixel.
struct CameraErrors {
  /// Relative, standard deviation of the pair's focal-length error: the calibration says
  /// f (1 + e), e drawn from N(0, focal^2), for both axes of both cameras. Range [0, 0.1].
  double focal = 0.003;
  /// Pixels of the decimated read-out, standard deviation of the pair's principal-point error
  /// on each axis (both cameras). Range [0, 20].
  double principal_point = 1.0;
  /// Pixels of the decimated read-out, standard deviation of the right camera's horizontal
  /// principal point's error against the left's: every disparity is read off by it.
  /// Range [0, 5].
  double disparity = 0.1;
  /// m, standard deviation on each axis of the error of the pair's mount on the tool (the
  /// hand-eye calibration's translation; both cameras move together). Range [0, 0.05].
  double hand_eye_position = 0.001;
  /// Degrees, standard deviation about each axis of the mount's rotation error. Range [0, 5].
  double hand_eye_rotation = 0.2;
  /// Grey levels (of 255), standard deviation of the white noise on each channel of each
  /// pixel of every image. Range [0, 50].
  double noise = 1.5;
  /// Pixels of the decimated read-out, standard deviation of the Gaussian blur of every
  /// image (defocus; twice as many pixels of a read-out twice as fine); 0 for none.
  /// Range [0, 5].
  double blur = 0.5;
};

/// Image size of each camera of the stereo pair (pixels), in its decimated (video)
/// read-out, how many times finer its full read-out is in each direction, and the
/// simulated camera's errors.
struct CameraSettings {
  int width = 640;
  int height = 240;
  int full_readout_factor = 2;
  CameraErrors errors;
};

/// Where the camera looks when the run starts: its centre C is `distance` metres in front of
/// `target` (a world point), on the horizontal line from the robot base to the target, with
/// the image rows horizontal.
struct CameraView {
  std::array<double, 3> target{1.2, 0.0, 1.0};
  double distance = 0.45;
};

/// Where a search leaves the robot before a book, against where it meant to stop: the
/// errors of the benchmarks' set-up (the referee's), each drawn once from the seed,
/// uniformly in +-the value. The defaults are the issue's: a holonomic base stops within
/// 3 cm and 3 degrees, and the view's height, set from the library map's shelf heights and a
/// book's label, is off by up to a centimetre.
struct ArrivalErrors {
  double position = 0.03;            ///< m, on each of the floor's axes. Range [0, 0.1].
  double yaw = 0.05235987755982988;  ///< rad (3 degrees; the file gives degrees). Range [0, 10 degrees].
  double camera_height = 0.01;       ///< m, the camera's height against the reading view's. Range [0, 0.05].
};

/// The simulated base's odometry: what it reads against where the base truly is. The error
/// at the start is the arrival's (the robot believes it stands where it meant to); as the
/// base moves, each read integrates the true motion since the last one, in the base's axes,
/// with a scale error per axis drawn once and a random walk that grows with the distance
/// travelled. The defaults are those of a mecanum-wheeled base on a library's floor (a 1%
/// scale error, a few millimetres and a fraction of a degree of walk per metre).
struct OdometryErrors {
  /// Standard deviation of each axis's scale error (forward, sideways, turn), drawn once:
  /// 0.01 reads a metre as 1 +- 0.01 m. Range [0, 0.2].
  double scale = 0.01;
  /// m / sqrt(m), the position's random walk per metre travelled. Range [0, 0.1].
  double position_walk = 0.003;
  /// rad / sqrt(m) (the file gives degrees), the heading's random walk per metre travelled
  /// or radian turned. Range [0, 5 degrees].
  double yaw_walk = 0.005235987755982988;
};

/// The robot's start: base pose on the floor (x, y in m, yaw in rad), the arm's joint
/// positions (rad), the gripper opening (m) and the first view; the errors of a set-up that
/// stands it before a book, and of its odometry.
struct RobotStart {
  std::array<double, 3> base{0.0, 0.0, 0.0};
  std::array<double, 7> arm{0.0, 0.5235987755982988, 0.0, 1.2217304763960306,
                            0.0, 1.0471975511965976, 0.0};  // 0 30 0 70 0 60 0 degrees
  double gripper_width = 0.02;
  CameraView view;
  ArrivalErrors arrival;
  OdometryErrors odometry;
};

/// A box standing on one board of the shelf.
struct ShelfBox {
  std::string name;
  int board = 0;                               ///< 0 is the bottom board
  double offset = 0.0;                         ///< from the shelf's left inner side to the box's left face (m)
  std::array<double, 3> size{0.1, 0.2, 0.25};  ///< width along the shelf, depth, height (m)
  std::array<double, 3> color{0.6, 0.2, 0.2};
};

/// A plain open shelf: two sides, a back, a top and evenly spaced boards.
/// Its frame: origin on the floor at the middle of the front edge, x along the shelf left to
/// right as seen from the front, y into the shelf, z up; `yaw` turns it about z.
struct Shelf {
  std::array<double, 2> position{1.2, 0.0};
  double yaw = -1.5707963267948966;
  double width = 1.0;
  double depth = 0.3;
  double height = 2.0;
  int boards = 5;
  double board_thickness = 0.02;
  std::array<double, 3> color{0.55, 0.38, 0.22};
  std::vector<ShelfBox> boxes;
};

/// A directional or spot light.
struct Light {
  std::array<double, 3> position{0.0, 0.0, 3.0};
  std::array<double, 3> direction{0.0, 0.0, -1.0};
  double diffuse = 0.6;
  double ambient = 0.1;
  bool directional = false;
  bool cast_shadow = false;
};

/// A person walking in the library, which the robot's map does not hold: a capsule 1.7 m tall
/// that walks its path to the end and back, pausing at each end. People are polite: one waits
/// while the robot's base is within `keep_away` of where it would step, and after `patience`
/// of waiting turns back. They are moved by the simulation (mocap bodies), not by physics, so
/// nothing pushes them.
struct Person {
  std::vector<std::array<double, 2>> path;  ///< m, map x y, at least 2 points
  double speed = 0.8;                       ///< m/s, in (0, 2]
  double pause = 2.0;                       ///< s at each end of the path, in [0, 60]
  double start = 0.0;                       ///< m along the path where the person is at time 0, in [0, length]
  double radius = 0.22;                     ///< m, the capsule's, in [0.1, 0.5]
  double keep_away = 0.9;                   ///< m from the base's centre, in [0, 3]
  double patience = 4.0;                    ///< s, in [0, 60]
};

/// Which books are free bodies; the rest are welded to their shelves, for speed (welded
/// books cost no degrees of freedom and no contacts). A book is free when its bookcase is
/// listed (or all are) and its centre lies within `dynamic_radius` of the robot's view target.
struct PhysicsSettings {
  bool all_dynamic = true;
  std::vector<std::string> dynamic_bookcases;  ///< used when not all_dynamic
  double dynamic_radius = 1e9;                 ///< m
  /// Welded books farther than this from the view target cannot be touched at all (visual
  /// only): MuJoCo 2.2.2 checks every moving geom against every static one each step.
  double collision_radius = 1.5;  ///< m
  /// Free books start asleep (sim::BookSleep): held where they were generated, in contact with
  /// nothing but what is awake, until something awake touches them. false: every free book is
  /// simulated from the start (what the settling test measures), several times slower.
  bool sleep = true;
  /// m, world: the centre of the free books' sphere (dynamic_radius) and of the touchable
  /// ones' (collision_radius). nullopt: robot.view.target
  std::optional<std::array<double, 3>> centre;
  const std::array<double, 3>& centre_or(const std::array<double, 3>& view_target) const {
    return centre ? *centre : view_target;
  }
  bool is_dynamic(const std::string& bookcase, const std::array<double, 3>& position,
                  const std::array<double, 3>& view_target) const;
  bool is_touchable(const std::array<double, 3>& position, const std::array<double, 3>& view_target) const;
};

/// The simulated wrist sensor's errors (a JR3-class six-axis sensor by default).
///
/// The defaults follow a JR3 67M25A-class sensor (200 N, 12 N m) read by the 500 Hz control
/// loop: it resolves about 0.025 N and shows 0.05-0.1 N of noise at full bandwidth, so 0.05 N
/// per filtered sample; before taring its offsets are a few newtons (2 N); thermal drift is
/// slow, 0.01 N/sqrt(s) gives about 0.08 N after a minute and 0.6 N after an hour. Torques
/// scale with the ranges' ratio (12 N m / 200 N = 0.06 m).
struct WristSensorSettings {
  double force_noise = 0.05;     ///< N, standard deviation of the white noise of each force axis, per sample
  double torque_noise = 0.003;   ///< N m
  double force_bias = 2.0;       ///< N, each force axis gets a constant offset drawn uniformly in +-force_bias
  double torque_bias = 0.12;     ///< N m
  double force_drift = 0.01;     ///< N / sqrt(s), random-walk drift of each force axis
  double torque_drift = 0.0006;  ///< N m / sqrt(s)
  double force_range = 200.0;    ///< N, readings saturate here (JR3 67M25A class)
  double torque_range = 12.0;    ///< N m
};

/// A whole scene as read from YAML.
struct SceneDescription {
  std::string name = "default";
  std::string source;  ///< the file it was read from, for messages
  CameraSettings camera;
  RobotStart robot;
  Shelf shelf;
  std::vector<Light> lights;
  /// Bookcases filled with procedural books (the `library` key: a mapping, or a library
  /// file's path relative to the scene file). Without it the scene has the plain shelf.
  std::optional<library::LibraryDescription> library;
  bool has_shelf = true;  ///< false when a library is given and no `shelf` key
  BookParameters books;
  LabelParameters labels;
  PhysicsSettings physics;
  WristSensorSettings sensor;  ///< the `sensor` key: errors of the simulated wrist sensor
  std::vector<Person> people;  ///< the `people` key: people walking, none by default

  /// Height of the top face of board `index` above the floor (m).
  double board_top(int index) const;
};

/// Reads a scene file. @throws InputError naming the file, the key and the line for unknown
/// keys, wrong types, impossible sizes and boxes that do not fit.
SceneDescription load_scene_file(const std::filesystem::path& file);
/// Reads scene YAML text; `source_name` is used in messages.
SceneDescription load_scene_string(const std::string& yaml, const std::string& source_name);

/// The default scene built into the program (the same text as scenes/default.yaml).
std::string default_scene_yaml();
/// The scene of `file`, or the built-in default scene when there is none (what every
/// command's `--scene` means). @throws InputError as load_scene_file.
SceneDescription load_scene_or_default(const std::optional<std::filesystem::path>& file);

}  // namespace librarian::scene
