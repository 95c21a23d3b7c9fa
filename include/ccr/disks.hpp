#pragma once
/// \file disks.hpp
/// The disks and cable holes of a robot in the world frame, at the configuration of the
/// last forward_kinematics: every disk frame of the discrete cable model (the base disk,
/// then disk_gaps disks per section at arc fractions k / disk_gaps, each section's end disk
/// included; the same disks whichever cable model the robot uses) and every hole a cable
/// passes through, both faces when the disks have a thickness (docs/cables.md, "Disks and
/// holes"). Also sample_backbone, the same frames at any spacing, for plotting and export.
///
/// disk_frames and hole_positions allocate nothing and never throw: they write into
/// storage the caller sized once from disk_count and hole_count (DiskRotations,
/// DiskPositions and HolePositions hold it inline, no heap, when given a capacity).
/// Built only on the chain's section accessors (section_base_rotation,
/// section_base_position, KinematicsData::sections) and the section's shape
/// (evaluate_section, section_shape).

#include <vector>

#include "ccr/kinematics.hpp"
#include "ccr/section.hpp"

namespace ccr {

/// Disks of the model: the base disk, then disk_gaps per section, 1 + n disk_gaps.
/// Disk d = i disk_gaps + k (k = 1..disk_gaps) is disk k of section i (0-based), at arc
/// fraction k / disk_gaps of it; disk i disk_gaps is the end disk of section i - 1 (the
/// base disk for i = 0).
template <typename S, int N>
int disk_count(const Model<S, N>& model) {
  return 1 + model.n * model.disk_gaps;
}

/// Disks cable c (0-based) passes: disks 0 .. (its section + 1) disk_gaps, its end disk included.
template <typename S, int N>
int cable_disk_count(const Model<S, N>& model, int c) {
  return 1 + (model.cable_section[c] + 1) * model.disk_gaps;
}

/// Points per hole: 2 (the entry face at z = -t/2 and the exit face at z = +t/2 of the
/// disk frame, in that order) when the disks have a thickness t > 0 (discrete model), else
/// 1 (the hole's centre, z = 0).
template <typename S, int N>
int hole_faces(const Model<S, N>& model) {
  return model.disk_thickness > S(0) ? 2 : 1;
}

/// Rows of hole_positions' output: hole_faces times the sum over cables of cable_disk_count.
template <typename S, int N>
int hole_count(const Model<S, N>& model) {
  int holes = 0;
  for (int c = 0; c < model.cable_count; ++c) holes += cable_disk_count(model, c);
  return hole_faces(model) * holes;
}

/// First row of cable c's holes in hole_positions' output: cable by cable in the model's
/// order, each from the base disk to its end disk, hole_faces rows per disk.
template <typename S, int N>
int hole_row(const Model<S, N>& model, int c) {
  int row = 0;
  for (int k = 0; k < c; ++k) row += cable_disk_count(model, k);
  return hole_faces(model) * row;
}

/// Storage for disk_frames: the rotations stacked, rows 3 d .. 3 d + 2 the world-from-disk
/// rotation of disk d; and one row per disk, its position [m]. MaxDisks > 0 holds them
/// inline (resize to disk_count, which must not exceed it); Dynamic (the default) on the heap.
template <typename S, int MaxDisks = Dynamic>
using DiskRotations = Eigen::Matrix<S, Eigen::Dynamic, 3, Eigen::RowMajor, times(3, MaxDisks), 3>;
template <typename S, int MaxDisks = Dynamic>
using DiskPositions = Eigen::Matrix<S, Eigen::Dynamic, 3, Eigen::RowMajor, MaxDisks, 3>;
/// Storage for hole_positions: one row per hole point [m] (hole_count rows).
template <typename S, int MaxHoles = Dynamic>
using HolePositions = Eigen::Matrix<S, Eigen::Dynamic, 3, Eigen::RowMajor, MaxHoles, 3>;

namespace detail {

/// Calls f(d, R, p) for the frames along the backbone at the last forward_kinematics:
/// d = 0 the base, then d = i per_section + k (k = 1..per_section) at arc fraction
/// k / per_section of section i, R the world-from-disk rotation (torsion-free), p its
/// origin [m]. Allocates nothing.
template <typename S, int N, typename F>
void for_each_backbone_frame(const Model<S, N>& model, const KinematicsData<S, N>& data, int per_section, F&& f) {
  f(0, model.base_rotation, model.base_position);
  SectionState<S> part;
  Mat3<S> R;
  Vec3<S> p;
  for (int i = 0; i < model.n; ++i) {
    const SectionState<S>& st = data.sections[i];
    const Mat3<S>& oR = section_base_rotation(model, data, i);
    const Vec3<S>& op = section_base_position(model, data, i);
    for (int k = 1; k <= per_section; ++k) {
      const S tau = S(k) / S(per_section);
      evaluate_section(tau * st.s, tau * st.u, tau * st.v, part);
      const SectionShape<S> shape = section_shape(part);
      R.noalias() = oR * shape.R;
      p = op;
      p.noalias() += oR * shape.p;
      f(i * per_section + k, static_cast<const Mat3<S>&>(R), static_cast<const Vec3<S>&>(p));
    }
  }
}

/// Writes the hole points of every cable through disk d (frame R, p) into holes.
template <typename S, int N, typename H>
CCR_ALWAYS_INLINE void write_disk_holes(const Model<S, N>& model, int d, const Mat3<S>& R, const Vec3<S>& p,
                                        H& holes) {
  const int faces = hole_faces(model);
  const S half = model.disk_thickness / S(2);
  int row = 0;  // the first row of cable c's holes
  for (int c = 0; c < model.cable_count; ++c) {
    const int disks = cable_disk_count(model, c);
    if (d < disks) {
      Vec3<S> centre = p;
      centre.noalias() += R.col(0) * model.cable_rc[c];
      centre.noalias() += R.col(1) * model.cable_rs[c];
      const int at = row + faces * d;
      if (faces == 1) {
        holes.row(at) = centre.transpose();
      } else {
        holes.row(at) = (centre - half * R.col(2)).transpose();
        holes.row(at + 1) = (centre + half * R.col(2)).transpose();
      }
    }
    row += faces * disks;
  }
}

}  // namespace detail

namespace detail {

/// disk_frames / hole_positions: checks the sizes of the outputs given (null: not wanted),
/// then writes them in one pass over the disks.
template <typename S, int N, typename DR, typename DP, typename DH>
Status write_disks(const Model<S, N>& model, const KinematicsData<S, N>& data, DR* rotations, DP* positions,
                   DH* holes) {
  const int disks = disk_count(model);
  if (data.status == Status::invalid_input || data.n != model.n ||
      (rotations && (rotations->rows() != 3 * disks || rotations->cols() != 3)) ||
      (positions && (positions->rows() != disks || positions->cols() != 3)) ||
      (holes && (holes->rows() != hole_count(model) || holes->cols() != 3)))
    return Status::invalid_input;
  for_each_backbone_frame(model, data, model.disk_gaps, [&](int d, const Mat3<S>& R, const Vec3<S>& p) {
    if (rotations) rotations->template block<3, 3>(3 * d, 0) = R;
    if (positions) positions->row(d) = p.transpose();
    if (holes) write_disk_holes(model, d, R, p, *holes);
  });
  return data.status;
}

}  // namespace detail

/// Every disk frame at the configuration of the last forward_kinematics (see disk_count
/// for the numbering): rows 3 d .. 3 d + 2 of rotations (3 disk_count x 3) the
/// world-from-disk rotation of disk d, torsion-free (z along the backbone; a hole at angle
/// sigma sits at sigma in every disk), row d of positions (disk_count x 3) its centre [m],
/// on the backbone. The disks of the discrete cable model, also for the continuous model.
/// Both pre-sized (DiskRotations, DiskPositions, or writable blocks). Allocates nothing;
/// returns invalid_input (writing nothing) if the last forward_kinematics failed or a size
/// is wrong, else that forward_kinematics' status.
template <typename S, int N, typename DR, typename DP>
Status disk_frames(const Model<S, N>& model, const KinematicsData<S, N>& data, const Eigen::MatrixBase<DR>& rotations,
                   const Eigen::MatrixBase<DP>& positions) {
  return detail::write_disks(model, data, &const_cast<Eigen::MatrixBase<DR>&>(rotations),
                             &const_cast<Eigen::MatrixBase<DP>&>(positions),
                             static_cast<Eigen::MatrixBase<DP>*>(nullptr));
}

/// Every hole a cable passes through, in the world frame [m], at the configuration of the
/// last forward_kinematics: cable by cable in the model's order (cable c from row
/// hole_row(model, c)), each from the base disk to its end disk (cable_disk_count(model, c)
/// disks, hole j in disk j), hole_faces rows per disk: the point
/// p + R (r cos sigma, r sin sigma, z) of disk frame (R, p) with z = -t/2 then +t/2 (the
/// faces, t = disk_thickness > 0, discrete model) or z = 0. holes is pre-sized, hole_count
/// x 3 (HolePositions, or a writable block). Allocates nothing; returns invalid_input
/// (writing nothing) if the last forward_kinematics failed or the size is wrong, else that
/// forward_kinematics' status.
///
/// The discrete model's length of cable c is the sum of the distances from each disk's
/// exit face to the next disk's entry face, plus t per gap (docs/cables.md: a cable runs
/// from the mid-plane of the base disk to the mid-plane of its end disk).
template <typename S, int N, typename DH>
Status hole_positions(const Model<S, N>& model, const KinematicsData<S, N>& data, const Eigen::MatrixBase<DH>& holes) {
  return detail::write_disks(model, data, static_cast<Eigen::MatrixBase<DH>*>(nullptr),
                             static_cast<Eigen::MatrixBase<DH>*>(nullptr), &const_cast<Eigen::MatrixBase<DH>&>(holes));
}

/// disk_frames and hole_positions in one pass over the disks (the same values).
template <typename S, int N, typename DR, typename DP, typename DH>
Status disk_frames(const Model<S, N>& model, const KinematicsData<S, N>& data, const Eigen::MatrixBase<DR>& rotations,
                   const Eigen::MatrixBase<DP>& positions, const Eigen::MatrixBase<DH>& holes) {
  return detail::write_disks(model, data, &const_cast<Eigen::MatrixBase<DR>&>(rotations),
                             &const_cast<Eigen::MatrixBase<DP>&>(positions),
                             &const_cast<Eigen::MatrixBase<DH>&>(holes));
}

/// Homogeneous 4x4 world-from-disk transforms along the backbone at the last
/// forward_kinematics: the base, then per_section frames per section at arc
/// fractions k / per_section (k = 1..per_section, so each section's end disk is
/// included), all torsion-free; with per_section = disk_gaps, the frames of disk_frames.
/// Set-up / plotting use: allocates the result (empty if per_section < 1 or the last
/// forward_kinematics failed).
template <typename S, int N>
std::vector<Mat4<S>> sample_backbone(const Model<S, N>& model, const KinematicsData<S, N>& data, int per_section) {
  std::vector<Mat4<S>> frames;
  if (per_section < 1 || data.status == Status::invalid_input) return frames;
  frames.resize(static_cast<std::size_t>(1 + model.n * per_section), Mat4<S>::Identity());
  detail::for_each_backbone_frame(model, data, per_section, [&frames](int d, const Mat3<S>& R, const Vec3<S>& p) {
    Mat4<S>& T = frames[static_cast<std::size_t>(d)];
    T.template topLeftCorner<3, 3>() = R;
    T.template topRightCorner<3, 1>() = p;
  });
  return frames;
}

/// Frames as rows of 16 numbers, each 4x4 matrix column-major (the CRVisToolkit format).
template <typename S>
MatX<S> frames_as_rows(const std::vector<Mat4<S>>& frames) {
  MatX<S> rows(static_cast<Eigen::Index>(frames.size()), 16);
  for (std::size_t k = 0; k < frames.size(); ++k)
    rows.row(static_cast<Eigen::Index>(k)) = Eigen::Map<const Eigen::Matrix<S, 1, 16>>(frames[k].data());
  return rows;
}

}  // namespace ccr
