#pragma once
// The bench side's road to a picture of the robot (issue 11): a robot exercise at a
// real bench hands the joint angles it reads anyway (GaitStreamer's cycles read every
// module's encoder position) and the ones it commands to a PoseSink, once per bus
// cycle. The live view (--view) and the video from encoder readings implement it in
// lab's sources on top of sim_robot; this header names no simulation type, so a
// bench-side program's headers stay free of MuJoCo and OpenGL (architecture tests).
#include <span>

namespace dofbox {

/// The robot's joints at one bus cycle.
struct JointPoseSample {
  double time_s{};                        ///< bench clock at the end of the cycle [s]
  std::span<const double> measured_rad;   ///< encoder positions, module order of the robot file
  std::span<const double> commanded_rad;  ///< setpoints in force, same order (empty: not known)
};

class PoseSink {
 public:
  virtual ~PoseSink() = default;
  /// Called on the exercise's thread every bus cycle: copies what it needs and returns
  /// at once (it must never slow the bus cycles down).
  virtual void offer_pose(const JointPoseSample& sample) = 0;
};

}  // namespace dofbox
