// A robot for the ROS tests: serves move_base goals by moving a simulated base pose (and
// publishing TF map -> base_link -> camera_rgb_optical_frame), follows the head commands and
// publishes joint_states, and publishes the frames the test bench renders on the standard camera
// topics with camera_info. A look's frame is rendered once the head has settled on a command
// after the last motion, so that its frames are the bench's captures in the sim's order.
//
//   test_robot_node --world FILE --seed N [--abort-goals K] [--camera-stops-after N] [--no-tf]
//                   [--stream] [--images N] [--head-stops-short RAD] [--ready FILE]
//
// --abort-goals K: the first K goals end aborted; --camera-stops-after N: no images after the
// N-th look's; --no-tf: no map -> base_link; --stream: a frame whenever the robot is still, with
// or without a head command since the last motion (a camera that streams); --images N: no images
// after the first N; --head-stops-short RAD: each head joint settles RAD short of its command
// (a head that does not reach it); --ready FILE: written once everything is up.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include <actionlib/server/simple_action_server.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/image_encodings.h>
#include <std_msgs/Float64.h>
#include <tf2_ros/transform_broadcaster.h>

#include "tests/hw/ros/robot_bench.h"

namespace {

using cogrec::BasePose2d;
using cogrec::RigidTransform;
using cogrec::testing::RobotBench;
using MoveBaseServer = actionlib::SimpleActionServer<move_base_msgs::MoveBaseAction>;

constexpr double kRateHz = 30.0;
constexpr double kBaseSpeedMps = 1.0;
constexpr double kHeadRateRadps = 1.5;
constexpr double kCommandSettleS = 0.1;

struct Options {
  std::string world, ready;
  unsigned seed = 1;
  int abort_goals = 0;
  int camera_stops_after = -1;
  bool tf = true;
  bool stream = false;
  int images = -1;
  double head_stops_short_rad = 0.0;
};

Options Parse(int argc, char** argv) {
  Options options;
  for (int k = 1; k < argc; ++k) {
    const std::string arg = argv[k];
    auto value = [&]() -> std::string {
      if (k + 1 >= argc) {
        std::fprintf(stderr, "test_robot_node: %s needs a value\n", arg.c_str());
        std::exit(2);
      }
      return argv[++k];
    };
    if (arg == "--world") options.world = value();
    else if (arg == "--seed") options.seed = static_cast<unsigned>(std::stoul(value()));
    else if (arg == "--abort-goals") options.abort_goals = std::stoi(value());
    else if (arg == "--camera-stops-after") options.camera_stops_after = std::stoi(value());
    else if (arg == "--no-tf") options.tf = false;
    else if (arg == "--stream") options.stream = true;
    else if (arg == "--images") options.images = std::stoi(value());
    else if (arg == "--head-stops-short") options.head_stops_short_rad = std::stod(value());
    else if (arg == "--ready") options.ready = value();
    else if (arg.rfind("__", 0) != 0) {
      std::fprintf(stderr, "test_robot_node: unknown argument %s\n", arg.c_str());
      std::exit(2);
    }
  }
  if (options.world.empty()) {
    std::fprintf(stderr, "test_robot_node: --world is required\n");
    std::exit(2);
  }
  return options;
}

geometry_msgs::TransformStamped Stamped(const RigidTransform& X, const std::string& parent,
                                        const std::string& child, const ros::Time& stamp) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = stamp;
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.transform.translation.x = X.translation().x();
  t.transform.translation.y = X.translation().y();
  t.transform.translation.z = X.translation().z();
  const Eigen::Quaterniond q(X.linear());
  t.transform.rotation.x = q.x();
  t.transform.rotation.y = q.y();
  t.transform.rotation.z = q.z();
  t.transform.rotation.w = q.w();
  return t;
}

double Toward(double from, double to, double step) {
  return std::abs(to - from) <= step ? to : from + std::copysign(step, to - from);
}

// Where a joint at `from` settles for `command` when it stops `short_rad` short of it.
double Settles(double from, double command, double short_rad) {
  if (std::abs(command - from) <= short_rad) return from;
  return command - std::copysign(short_rad, command - from);
}

class TestRobot {
 public:
  TestRobot(const Options& options, ros::NodeHandle& node)
      : options_(options), bench_(options.world, options.seed), node_(node),
        server_(node, "move_base", [this](const auto& goal) { Execute(goal); }, false) {
    base_ = bench_.start();
    pan_ = pan_target_ = bench_.start_pan_rad();
    tilt_ = tilt_target_ = bench_.start_tilt_rad();
    rgb_ = node.advertise<sensor_msgs::Image>("/camera/rgb/image_color", 2);
    depth_ = node.advertise<sensor_msgs::Image>("/camera/depth_registered/image_raw", 2);
    info_ = node.advertise<sensor_msgs::CameraInfo>("/camera/rgb/camera_info", 2);
    joints_ = node.advertise<sensor_msgs::JointState>("/joint_states", 10);
    pan_sub_ = node.subscribe<std_msgs::Float64>(
        "/head/pan_controller/command", 2, [this](const std_msgs::Float64::ConstPtr& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          pan_target_ = Settles(pan_, m->data, options_.head_stops_short_rad);
          Commanded();
        });
    tilt_sub_ = node.subscribe<std_msgs::Float64>(
        "/head/tilt_controller/command", 2, [this](const std_msgs::Float64::ConstPtr& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          tilt_target_ = Settles(tilt_, m->data, options_.head_stops_short_rad);
          Commanded();
        });
    server_.start();
  }

  // One tick: the head and base move, TF and joint_states go out, and the camera when still.
  void Tick() {
    const ros::Time stamp = ros::Time::now();
    std::unique_lock<std::mutex> lock(mutex_);
    const double head_step = kHeadRateRadps / kRateHz;
    pan_ = Toward(pan_, pan_target_, head_step);
    tilt_ = Toward(tilt_, tilt_target_, head_step);
    if (goal_) {
      const double dx = goal_->x_m - base_.x_m, dy = goal_->y_m - base_.y_m;
      const double left = std::hypot(dx, dy), step = kBaseSpeedMps / kRateHz;
      if (left <= step) {
        base_ = *goal_;
        goal_.reset();
      } else {
        base_.x_m += dx / left * step;
        base_.y_m += dy / left * step;
      }
    }
    const BasePose2d base = base_;
    const double pan = pan_, tilt = tilt_;
    // Pan and tilt come as two messages: a look waits a little for both.
    const bool still = !goal_ && pan_ == pan_target_ && tilt_ == tilt_target_ &&
                       (stamp - last_command_).toSec() >= kCommandSettleS;
    const bool render = still && (commanded_ || options_.stream) && !view_ &&
                        (options_.camera_stops_after < 0 || looks_ < options_.camera_stops_after);
    const std::uint64_t generation = generation_;
    std::shared_ptr<const RobotBench::View> view = view_;
    lock.unlock();

    if (options_.tf) {
      broadcaster_.sendTransform(Stamped(base.ToTransform(), "map", "base_link", stamp));
    }
    broadcaster_.sendTransform(
        Stamped(bench_.X_BC(pan, tilt), "base_link", "camera_rgb_optical_frame", stamp));
    broadcaster_.sendTransform(
        Stamped(bench_.X_BD(pan, tilt), "base_link", "camera_depth_optical_frame", stamp));
    sensor_msgs::JointState joints;
    joints.header.stamp = stamp;
    joints.name = {"head_pan_joint", "head_tilt_joint"};
    joints.position = {pan, tilt};
    joints_.publish(joints);
    PublishInfo(stamp);

    if (render) {
      view = std::make_shared<const RobotBench::View>(bench_.Render(base, pan, tilt));
      ++looks_;
      lock.lock();
      // A command that came while rendering makes this frame stale.
      if (generation_ == generation) view_ = view;
      else view.reset();
      lock.unlock();
    }
    // Images at 10 Hz (every third tick): enough for a robot that waits for a still frame.
    if (view && still && ++ticks_ % 3 == 0 &&
        (options_.images < 0 || published_ < options_.images)) {
      PublishView(*view, stamp);
      ++published_;
    }
  }

 private:
  // A new head command: the next still moment is a new look (mutex_ held).
  void Commanded() {
    commanded_ = true;
    view_.reset();
    ++generation_;
    last_command_ = ros::Time::now();
  }

  void Execute(const move_base_msgs::MoveBaseGoalConstPtr& goal) {
    const auto& p = goal->target_pose.pose;
    BasePose2d target{p.position.x, p.position.y,
                      2.0 * std::atan2(p.orientation.z, p.orientation.w)};
    const bool abort = served_++ < options_.abort_goals;
    // One line a goal on stdout (the test reads it from the log).
    std::printf("goal %.4f %.4f %.4f %s\n", target.x_m, target.y_m, target.yaw_rad,
                abort ? "aborted" : "served");
    std::fflush(stdout);
    if (abort) {
      server_.setAborted(move_base_msgs::MoveBaseResult(), "test robot: goal aborted");
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      goal_ = target;
      view_.reset();
      ++generation_;
      commanded_ = false;
    }
    ros::Rate rate(kRateHz);
    for (;;) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!goal_) break;
      }
      if (server_.isPreemptRequested() || !ros::ok()) {
        std::lock_guard<std::mutex> lock(mutex_);
        goal_.reset();
        server_.setPreempted();
        return;
      }
      rate.sleep();
    }
    // The goal's pose goes out on TF before the result.
    rate.sleep();
    rate.sleep();
    server_.setSucceeded();
  }

  void PublishView(const RobotBench::View& view, const ros::Time& stamp) {
    sensor_msgs::Image rgb;
    rgb.header.stamp = stamp;
    rgb.header.frame_id = "camera_rgb_optical_frame";
    rgb.width = static_cast<std::uint32_t>(view.K.width);
    rgb.height = static_cast<std::uint32_t>(view.K.height);
    rgb.encoding = sensor_msgs::image_encodings::RGB8;
    rgb.step = 3 * rgb.width;
    rgb.data = view.rgb;
    rgb_.publish(rgb);
    sensor_msgs::Image depth;
    depth.header = rgb.header;
    depth.width = rgb.width;
    depth.height = rgb.height;
    depth.encoding = sensor_msgs::image_encodings::TYPE_32FC1;
    depth.step = 4 * depth.width;
    depth.data.resize(view.depth_m.size() * 4);
    std::memcpy(depth.data.data(), view.depth_m.data(), depth.data.size());
    depth_.publish(depth);
  }

  void PublishInfo(const ros::Time& stamp) {
    const cogrec::CameraIntrinsics K = bench_.rgb_intrinsics();
    sensor_msgs::CameraInfo info;
    info.header.stamp = stamp;
    info.header.frame_id = "camera_rgb_optical_frame";
    info.width = static_cast<std::uint32_t>(K.width);
    info.height = static_cast<std::uint32_t>(K.height);
    info.distortion_model = "plumb_bob";
    info.D = {0.0, 0.0, 0.0, 0.0, 0.0};
    info.K = {K.fx, 0.0, K.cx, 0.0, K.fy, K.cy, 0.0, 0.0, 1.0};
    info.P = {K.fx, 0.0, K.cx, 0.0, 0.0, K.fy, K.cy, 0.0,
              0.0, 0.0, 1.0, 0.0};
    info_.publish(info);
  }

  Options options_;
  RobotBench bench_;
  ros::NodeHandle& node_;
  MoveBaseServer server_;
  tf2_ros::TransformBroadcaster broadcaster_;
  ros::Publisher rgb_, depth_, info_, joints_;
  ros::Subscriber pan_sub_, tilt_sub_;
  int served_ = 0;
  int looks_ = 0;
  int ticks_ = 0;
  int published_ = 0;

  std::mutex mutex_;
  BasePose2d base_;
  std::optional<BasePose2d> goal_;
  // The joints and where they are going (the command, or short of it).
  double pan_ = 0.0, tilt_ = 0.0, pan_target_ = 0.0, tilt_target_ = 0.0;
  // A head command came since the last base motion; the frame of that look once rendered.
  bool commanded_ = false;
  ros::Time last_command_;
  std::shared_ptr<const RobotBench::View> view_;
  std::uint64_t generation_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "cogrec_test_robot", ros::init_options::NoRosout);
  const Options options = Parse(argc, argv);
  ros::NodeHandle node;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  TestRobot robot(options, node);
  if (!options.ready.empty()) std::ofstream(options.ready) << "ready\n";
  ros::Rate rate(kRateHz);
  while (ros::ok()) {
    robot.Tick();
    rate.sleep();
  }
  return 0;
}
