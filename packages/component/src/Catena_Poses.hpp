#pragma once
/// \file Catena_Poses.hpp
/// The poses in a results file: each body's world position and orientation,
/// the frames of the cut and loop joints, and the points of a simple
/// geometry per body (a line from its inboard joint to each child joint, a
/// box at its mass center) that results::writeXdmf() turns into an XDMF
/// file for ParaView and `catena render` draws (layout in docs/results.md).
#include <string>
#include <vector>

#include "Dynamics_BodyKinematics.hpp"
#include "Model_CutSet.hpp"
#include "Results_Writer.hpp"

namespace catena::component {

class PoseOutput {
public:
  /// \param cuts the cut set of a hybrid run (its frames are written), or null
  /// \param visualSize box edges per body, body axes [m] (nbody; zero or
  ///   missing: 0.2 of the body's largest joint or mass-center offset)
  PoseOutput(const model::Model& m, const model::CutSet* cuts, const std::vector<model::Vec3>& visualSize);

  /// Defines the series (poses/..., visual/points) and writes the tables
  /// (visual/topology, visual/cell_body, visual/box_size, names).
  void define(results::ResultsWriter& w);
  /// Sets the series of the open row from every body's kinematics.
  void set(results::ResultsWriter& w, const dynamics::BodyKinematics& kin);

  int pointCount() const { return npoints_; }

private:
  /// a joint frame on a body: pose in that body's computational frame (body -1: world)
  struct Frame {
    int body = -1;
    model::Pose pose;
  };
  model::Vec3 framePosition(const Frame& f, const dynamics::BodyKinematics& kin) const;
  model::Mat3 frameRotation(const Frame& f, const dynamics::BodyKinematics& kin) const;

  const model::Model& m_;
  std::vector<std::string> frameNames_;  ///< cut and loop joints whose frames are written
  std::vector<Frame> jointFrames_;       ///< Jp, Jc of each of them
  std::vector<Frame> childJoints_;       ///< Jp of every joint with a parent body (geometry points)
  std::vector<model::Vec3> half_;        ///< half box edges per body
  int npoints_ = 0;
  int position_ = -1, orientation_ = -1, com_ = -1, framePos_ = -1, frameRot_ = -1, points_ = -1;
  std::vector<double> buf_;
};

}  // namespace catena::component
