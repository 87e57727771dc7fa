#include "sim/world.h"

#include <array>
#include <cmath>
#include <sstream>

#include "robot/util/atomic_file.h"
#include "robot/util/check.h"
#include "robot/util/input_error.h"
#include "robot/util/mjcf_text.h"
#include "sim/mujoco_handles.h"

namespace vtrb::sim {
namespace {

int RequireId(const mjModel* model, mjtObj type, const char* name) {
  const int id = mj_name2id(model, type, name);
  VTRB_CHECK(id >= 0);
  return id;
}

}  // namespace

struct World::Impl {
  ModelPtr model;
  DataPtr data;
};

std::string ComposeWorldMjcf(const scenes::GeneratedWorld& scene, const World::Config& config) {
  const robot::StereoRig rig(config.rig);
  const robot::GrizzlyMjcf grizzly = robot::MakeGrizzlyMjcf(config.grizzly, rig);
  const double extent = scene.extent_m;

  // Clip planes, fog and the shadow box are fractions of the extent in MJCF: convert from metres.
  const double znear_m = 0.05;
  const double zfar_m = 600.0;
  std::ostringstream xml;
  xml << "<mujoco model=\"" << scene.name << "\">\n"
      << "  <compiler angle=\"degree\" texturedir=\"" << scene.directory.string() << "\"/>\n"
      << "  <option timestep=\"" << MjcfNumber(config.timestep_ns * 1e-9)
      << "\" integrator=\"implicit\" cone=\"elliptic\" impratio=\"10\"/>\n"
      << "  <size nconmax=\"400\" njmax=\"2000\"/>\n"
      << "  <statistic extent=\"" << MjcfNumber(extent) << "\" center=\"0 0 0\"/>\n"
      << "  <visual>\n"
      << "    <global offwidth=\"" << rig.width() << "\" offheight=\"" << rig.height() << "\"/>\n"
      << "    <quality shadowsize=\"" << config.shadow_map_px << "\" offsamples=\""
      << config.multisamples << "\" numslices=\"" << config.mesh_slices << "\" numstacks=\""
      << config.mesh_stacks << "\" numquads=\"1\"/>\n"
      << "    <map znear=\"" << MjcfNumber(znear_m / extent) << "\" zfar=\""
      << MjcfNumber(zfar_m / extent) << "\" shadowclip=\""
      << MjcfNumber(config.shadow_half_width_m / extent) << "\" fogstart=\""
      << MjcfNumber(1000.0 / extent) << "\" fogend=\"" << MjcfNumber(2000.0 / extent) << "\"/>\n"
      << "    <headlight active=\"0\" ambient=\"0 0 0\" diffuse=\"0 0 0\" specular=\"0 0 0\"/>\n"
      << "  </visual>\n"
      << "  <asset>\n"
      << "    <texture name=\"sky\" type=\"skybox\" builtin=\"gradient\" rgb1=\"0.42 0.60 0.86\" "
      << "rgb2=\"0.86 0.90 0.95\" width=\"256\" height=\"256\"/>\n"
      << scene.assets_xml << grizzly.assets << "  </asset>\n"
      << "  <worldbody>\n"
      // The sun: directional, casting shadows; the renderer sets its direction and colour per
      // frame.
      << "    <light name=\"sun\" mode=\"fixed\" directional=\"true\" castshadow=\"true\" "
      << "pos=\"0 0 100\" dir=\"0 0 -1\" diffuse=\"0.8 0.8 0.8\" ambient=\"0 0 0\" "
      << "specular=\"0.2 0.2 0.2\"/>\n"
      // The sky: a light from straight up that casts no shadows and carries the ambient light, so
      // that shadows keep the sky's light and one light is always active (without any, MuJoCo adds
      // a grey ambient of 0.3: at night this light is all but black).
      << "    <light name=\"sky\" mode=\"fixed\" directional=\"true\" castshadow=\"false\" "
      << "pos=\"0 0 100\" dir=\"0 0 -1\" diffuse=\"0 0 0\" ambient=\"0.3 0.3 0.3\" "
      << "specular=\"0 0 0\"/>\n"
      << scene.worldbody_xml << grizzly.body << "  </worldbody>\n"
      << "  <actuator>\n"
      << grizzly.actuators << "  </actuator>\n"
      << "</mujoco>\n";
  return xml.str();
}

World::World(const scenes::GeneratedWorld& scene, const Config& config)
    : impl_(std::make_unique<Impl>()),
      config_(config),
      rig_(config.rig),
      route_(scene.route),
      name_(scene.name),
      street_lamps_(scene.street_lamps),
      texture_seed_(scene.texture_seed) {
  if (config.timestep_ns <= 0 || config.timestep_ns > 20'000'000) {
    throw InputError("world: timestep_ns must be in (0, 20 ms]");
  }

  // Write the composed model next to the scene's textures, then compile it.
  std::filesystem::create_directories(scene.directory);
  mjcf_path_ = scene.directory / (scene.name + "_grizzly.xml");
  WriteFileAtomically(mjcf_path_, ComposeWorldMjcf(scene, config));
  std::array<char, 1024> error{};
  impl_->model.reset(mj_loadXML(mjcf_path_.c_str(), nullptr, error.data(), error.size()));
  if (!impl_->model) {
    throw InputError(mjcf_path_.string() + ": MuJoCo rejected the world: " + error.data());
  }
  if (error[0] != '\0') {
    throw InputError(mjcf_path_.string() + ": MuJoCo warning: " + error.data());
  }
  impl_->data.reset(mj_makeData(impl_->model.get()));
  VTRB_CHECK(impl_->data != nullptr);

  // Look up the elements the simulation drives and reads.
  const mjModel* m = impl_->model.get();
  const int root = RequireId(m, mjOBJ_JOINT, robot::GrizzlyNames::kRootJoint);
  root_joint_qpos_ = m->jnt_qposadr[root];
  root_joint_dof_ = m->jnt_dofadr[root];
  chassis_body_ = RequireId(m, mjOBJ_BODY, robot::GrizzlyNames::kRootBody);
  left_camera_id_ = RequireId(m, mjOBJ_CAMERA, robot::GrizzlyNames::kLeftCamera);
  right_camera_id_ = RequireId(m, mjOBJ_CAMERA, robot::GrizzlyNames::kRightCamera);
  sun_light_id_ = RequireId(m, mjOBJ_LIGHT, "sun");
  sky_light_id_ = RequireId(m, mjOBJ_LIGHT, "sky");
  headlight_ids_ = {RequireId(m, mjOBJ_LIGHT, robot::GrizzlyNames::kHeadlightLeft),
                    RequireId(m, mjOBJ_LIGHT, robot::GrizzlyNames::kHeadlightRight)};
  for (const char* name : robot::GrizzlyNames::kWheelActuators) {
    wheel_actuators_.push_back(RequireId(m, mjOBJ_ACTUATOR, name));
  }
  mj_forward(m, impl_->data.get());
}

World::~World() = default;

const mjModel_* World::model() const { return impl_->model.get(); }
mjData_* World::data() const { return impl_->data.get(); }

void World::PlaceVehicle(double x, double y, double yaw, double settle_s) {
  mjModel* m = impl_->model.get();
  mjData* d = impl_->data.get();

  // Reset the state and stand the vehicle just above the ground, wheels at rest. The ray cast
  // for the ground needs the geoms' poses, which a reset clears.
  mj_resetData(m, d);
  mj_kinematics(m, d);
  const double ground = GroundHeight(x, y);
  mjtNum* q = d->qpos + root_joint_qpos_;
  q[0] = x;
  q[1] = y;
  q[2] = ground + config_.grizzly.wheel_radius_m + 0.01;
  q[3] = std::cos(0.5 * yaw);
  q[4] = 0.0;
  q[5] = 0.0;
  q[6] = std::sin(0.5 * yaw);
  SetTwist({});
  mj_forward(m, d);

  // Let the suspension settle, then restart the clock.
  const auto settle_steps =
      static_cast<std::int64_t>(std::llround(settle_s * 1e9)) / config_.timestep_ns;
  for (std::int64_t i = 0; i < settle_steps; ++i) mj_step(m, d);
  t_ns_ = 0;
}

void World::PlaceOnRoute(double distance_m, double settle_s) {
  const Eigen::Vector2d p = route_.PointAt(distance_m);
  PlaceVehicle(p.x(), p.y(), route_.HeadingAt(distance_m), settle_s);
}

void World::SetTwist(const robot::TwistCommand& twist) {
  const robot::WheelSpeeds w = robot::SkidSteerWheelSpeeds(twist, config_.grizzly);
  mjData* d = impl_->data.get();
  const std::array<double, 4> speeds = {w.front_left, w.front_right, w.rear_left, w.rear_right};
  for (std::size_t i = 0; i < 4; ++i) d->ctrl[wheel_actuators_[i]] = speeds[i];
}

void World::Step() {
  mj_step(impl_->model.get(), impl_->data.get());
  t_ns_ += config_.timestep_ns;
}

void World::StepFor(std::int64_t duration_ns, const std::function<void()>& after_step) {
  const std::int64_t end = t_ns_ + duration_ns;
  while (t_ns_ + config_.timestep_ns <= end) {
    Step();
    if (after_step) after_step();
  }
}

Pose3 World::T_world_vehicle() const {
  const mjData* d = impl_->data.get();
  const mjtNum* p = d->xpos + 3 * chassis_body_;
  const mjtNum* q = d->xquat + 4 * chassis_body_;
  Pose3 T = Pose3::Identity();
  T.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  T.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  return T;
}

robot::TwistCommand World::VehicleTwist() const {
  // The free joint's velocity: linear in the world frame, angular in the body frame.
  const mjData* d = impl_->data.get();
  const mjtNum* v = d->qvel + root_joint_dof_;
  const Pose3 T = T_world_vehicle();
  const Eigen::Vector3d linear_vehicle = T.linear().transpose() * Eigen::Vector3d(v[0], v[1], v[2]);
  const Eigen::Vector3d angular_body(v[3], v[4], v[5]);
  const Eigen::Vector3d angular_world = T.linear() * angular_body;
  return {.linear_mps = linear_vehicle.x(), .angular_radps = angular_world.z()};
}

robot::WheelSpeeds World::WheelSpeeds() const {
  // The velocity actuators' own velocities: the hinge speeds times the gear, in the commands' sign.
  const mjData* d = impl_->data.get();
  const auto speed = [&](std::size_t i) { return d->actuator_velocity[wheel_actuators_[i]]; };
  return {.front_left = speed(0),
          .front_right = speed(1),
          .rear_left = speed(2),
          .rear_right = speed(3)};
}

double World::GroundHeight(double x, double y) const {
  // Cast down from high above, ignoring the robot (body exclusion) and non-colliding visuals.
  const mjModel* m = impl_->model.get();
  const mjData* d = impl_->data.get();
  const mjtNum down[3] = {0.0, 0.0, -1.0};
  const mjtByte groups[mjNGROUP] = {1, 0, 0, 0, 0, 0};  // group 0: the static world
  // MuJoCo 2.2's ray test takes planes whatever their group: past a visual-only one (a track,
  // which collides with nothing), cast on from just below it.
  double top = 1000.0;
  for (int hits = 0; hits < 16; ++hits) {
    const mjtNum start[3] = {x, y, top};
    int hit_geom = -1;
    const mjtNum distance = mj_ray(m, d, start, down, groups, 1, chassis_body_, &hit_geom);
    if (distance < 0) return 0.0;
    if (m->geom_contype[hit_geom] != 0 || m->geom_conaffinity[hit_geom] != 0) {
      return top - distance;
    }
    top -= distance + 1e-4;
  }
  return 0.0;  // nothing but visual planes: no ground found
}

bool World::RayBlocked(const Eigen::Vector3d& from_world, const Eigen::Vector3d& direction_world,
                       double max_distance_m) const {
  // Cast against every geom group, the robot's chassis body excluded (the camera sits on it).
  const mjModel* m = impl_->model.get();
  const mjData* d = impl_->data.get();
  const Eigen::Vector3d dir = direction_world.normalized();
  const mjtNum start[3] = {from_world.x(), from_world.y(), from_world.z()};
  const mjtNum vec[3] = {dir.x(), dir.y(), dir.z()};
  int hit_geom = -1;
  const mjtNum distance = mj_ray(m, d, start, vec, nullptr, 1, chassis_body_, &hit_geom);
  return distance >= 0 && distance <= max_distance_m;
}

int World::WarningCount() const {
  int total = 0;
  for (const mjWarningStat& w : impl_->data->warning) total += w.number;
  return total;
}

}  // namespace vtrb::sim
