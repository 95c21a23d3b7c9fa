/// \file bind_workspace.cpp
/// batch/workspace.hpp: Robot.workspace, sampled tip points, statuses, dexterity and cable
/// travel, the voxel volume and its convergence, streamed in chunks with the GIL released.

#include <ccr/batch/workspace.hpp>

#include <array>
#include <cmath>
#include <cstdio>

#include "common.hpp"
#include "integer_arg.hpp"

namespace pyccr {

namespace {

/// One of a few named values: obj must be a str among names (CcrError naming the argument
/// and the names otherwise).
template <typename E, std::size_t K>
E choice_arg(py::handle obj, const std::string& arg, const std::array<std::pair<const char*, E>, K>& names) {
  std::string rule = "must be ";
  for (std::size_t i = 0; i < K; ++i)
    rule += std::string(i == 0 ? "" : i + 1 == K ? " or " : ", ") + "'" + names[i].first + "'";
  if (!py::isinstance<py::str>(obj)) fail(arg + " = " + py::repr(obj).cast<std::string>() + ": " + rule);
  const std::string name = obj.cast<std::string>();
  for (const auto& n : names)
    if (name == n.first) return n.second;
  fail(arg + " = '" + name + "': " + rule);
}

ccr::Sampling sampling_arg(py::handle obj) {
  return choice_arg<ccr::Sampling, 3>(
      obj, "sampling", {{{"uniform", ccr::Sampling::uniform}, {"halton", ccr::Sampling::halton}, {"grid", ccr::Sampling::grid}}});
}

ccr::Density density_arg(py::handle obj) {
  return choice_arg<ccr::Density, 2>(obj, "density",
                                     {{{"parameters", ccr::Density::parameters}, {"volume", ccr::Density::volume}}});
}

/// The warning Robot.workspace gives when the samples do not fill the voxels
/// (WorkspaceSummary::saturated false): what changed, and the samples the law predicts.
std::string unsaturated_note(const ccr::WorkspaceSummary& s, double voxel) {
  char text[400];
  std::snprintf(text, sizeof text,
                "volume: %ld samples do not fill the voxels of %g m: corrected_volume is %.3g m^3 after them and "
                "%.3g m^3 after half of them, so extrapolated_volume (%.3g m^3) is not to be trusted; about %.2g "
                "samples are needed, or a larger voxel",
                s.samples, voxel, s.corrected_volume, s.half_corrected_volume, s.extrapolated_volume, s.samples_needed);
  return text;
}

/// box: None or (n, 3) rows (beta_max [rad], s_min [m], s_max [m]).
std::vector<ccr::SampleRange<double>> box_arg(const Robot& robot, py::handle obj) {
  std::vector<ccr::SampleRange<double>> box;
  if (obj.is_none()) return box;
  const Array a = matrix_arg(obj, "box", robot.n(), 3);
  for (int i = 0; i < robot.n(); ++i) box.push_back({a.at(i, 0), a.at(i, 1), a.at(i, 2)});
  return box;
}

/// The largest count (samples, keep, chunk, max_voxels): 2^53, so that every count and
/// every sample's index is exact as a double (the convergence rows hold them so).
constexpr long long kMaxCount = 1LL << 53;

/// A count in lo..2^53 (CcrError naming it and the rule).
long count_arg(py::handle obj, const std::string& name, long lo) {
  return integer_arg(obj, name, py::int_(lo), py::int_(kMaxCount), std::to_string(lo) + "..2^53").cast<long>();
}

/// What a progress callback returned: None or True go on, False stops (CcrError otherwise).
bool progress_goes_on(py::handle returned) {
  return returned.is_none() || bool_arg(returned, "progress: the callback's return value (None or True: go on; False: stop)");
}

/// How the warning below ends: what bounds the bending (python -m pyccr.workspace says its option instead).
constexpr const char* kBendingBoundHint = "a box (beta_max per section) bounds it";

/// The warning Robot.workspace gives when a section's bending range is infinite in the
/// limits and so was sampled up to its curvature limit kappa_lim s_max (often several
/// turns), or "" when none is.
std::string unbounded_bending_note(const Robot& robot, const std::vector<ccr::SampleRange<double>>& ranges) {
  std::string sections;
  robot.visit([&](const auto& model) {
    for (int i = 0; i < model.n; ++i) {
      if (std::isfinite(model.beta_max[i])) continue;
      char text[96];
      const double b = ranges[std::size_t(i)].beta_max;
      std::snprintf(text, sizeof text, "section %d up to %.3g rad (%.0f deg)", i + 1, b, b * (180 / 3.14159265358979323846));
      sections += (sections.empty() ? "" : ", ") + std::string(text);
    }
  });
  if (sections.empty()) return "";
  return "limits.beta_max is infinite, so the bending was sampled up to the curvature limit kappa_lim s_max: " + sections +
         "; " + kBendingBoundHint;
}

}  // namespace

void bind_workspace(py::module_& m) {
  auto robot = py::reinterpret_borrow<py::class_<Robot>>(m.attr("Robot"));
  robot.def(
      "workspace",
      [](const Robot& self, py::object samples_obj, py::object sampling_obj, py::object seed_obj, py::object box_obj,
         py::object voxel_obj, py::object max_voxels_obj, py::object density_obj, py::object dexterity_obj, py::object cables_obj,
         py::object configurations_obj, py::object keep_obj, py::object chunk_obj, py::object threads_obj, py::object progress) {
        ccr::WorkspaceOptions<double> o;
        o.samples = count_arg(samples_obj, "samples", 1);
        o.sampling = sampling_arg(sampling_obj);
        o.density = density_arg(density_obj);
        o.seed = integer_arg(seed_obj, "seed", py::int_(0), py::int_(~0ULL), "0..2^64 - 1").cast<std::uint64_t>();
        o.box = box_arg(self, box_obj);
        if (!voxel_obj.is_none()) {
          o.voxel = scalar_arg(voxel_obj, "voxel");
          ccr::VoxelSet::check_voxel(o.voxel);
        }
        o.max_voxels = count_arg(max_voxels_obj, "max_voxels", 1);
        const bool dexterity = bool_arg(dexterity_obj, "dexterity"), cables = bool_arg(cables_obj, "cables"),
                   configurations = bool_arg(configurations_obj, "configurations");
        o.dexterity = dexterity;
        o.cables = cables;
        o.configurations = configurations;
        o.chunk = count_arg(chunk_obj, "chunk", 1);
        o.threads = threads_obj.is_none() ? 0 : int_arg(threads_obj, "threads", 1, 1024);
        if (progress.is_none() || (PyBool_Check(progress.ptr()) && progress.cast<bool>() == false)) {
          progress = py::none();
        } else if (PyBool_Check(progress.ptr())) {
          progress = py::module_::import("pyccr._progress").attr("ProgressBar")("workspace");
        } else if (!PyCallable_Check(progress.ptr())) {
          fail("progress: must be None, a bool or a callable(done, total)");
        }
        // The size of the sampled set (a grid rounds down), so that the kept rows can be
        // allocated, and the ranges it samples.
        std::vector<ccr::SampleRange<double>> ranges;
        const long total = self.visit([&](const auto& model) {
          const ccr::ConfigurationSampler<double, sections_of<decltype(model)>> sampler(model, o.sampling, o.samples,
                                                                                         o.seed, o.box, o.density);
          ranges = sampler.ranges();
          return sampler.size();
        });
        const long keep = keep_obj.is_none() ? std::min(total, 1000000L) : std::min(total, count_arg(keep_obj, "keep", 0));
        if (o.box.empty()) {
          const std::string note = unbounded_bending_note(self, ranges);
          if (!note.empty() && PyErr_WarnEx(PyExc_UserWarning, note.c_str(), 1) != 0) throw py::error_already_set();
        }
        const long stride = keep == 0 ? total + 1 : (total + keep - 1) / keep;  // keep sample k when k % stride == 0
        const long kept = keep == 0 ? 0 : (total + stride - 1) / stride;
        const py::ssize_t K = kept, dof = self.dof();
        py::array_t<double> points = new_array({K, 3});
        py::array_t<std::int8_t> status({K});
        py::array_t<double> q = new_array({configurations ? K : 0, dof}), sigma = new_array({dexterity ? K : 0}),
                            w = new_array({dexterity ? K : 0}), travel = new_array({cables ? K : 0});
        double *P = points.mutable_data(), *Qo = q.mutable_data(), *Sg = sigma.mutable_data(), *W = w.mutable_data(),
               *T = travel.mutable_data();
        std::int8_t* St = status.mutable_data();
        ccr::WorkspaceSummary summary;
        bool interrupted = false;
        {
          py::gil_scoped_release release;
          self.visit([&](const auto& model) {
            summary = ccr::explore_workspace(model, o, [&](const ccr::WorkspaceChunk<double>& c) {
              for (long r = kept == 0 ? c.count : (stride - c.begin % stride) % stride; r < c.count; r += stride) {
                const long k = (c.begin + r) / stride;
                for (int a = 0; a < 3; ++a) P[3 * k + a] = c.positions[3 * r + a];
                St[k] = static_cast<std::int8_t>(c.status[r]);
                if (c.configurations)
                  for (py::ssize_t j = 0; j < dof; ++j) Qo[k * dof + j] = c.configurations[r * dof + j];
                if (c.sigma_min) {
                  Sg[k] = c.sigma_min[r];
                  W[k] = c.manipulability[r];
                }
                if (c.travel) T[k] = c.travel[r];
              }
              py::gil_scoped_acquire gil;
              if (PyErr_CheckSignals() != 0) {  // Ctrl-C: stop, raise KeyboardInterrupt below
                interrupted = true;
                return false;
              }
              if (!progress.is_none()) {
                if (!progress_goes_on(progress(c.begin + c.count, total))) return false;
              }
              return true;
            });
          });
        }
        if (interrupted) throw py::error_already_set();
        py::dict d;
        d["points"] = points;
        d["status"] = status;
        if (configurations) d["q"] = q;
        if (dexterity) {
          d["sigma_min"] = sigma;
          d["manipulability"] = w;
        }
        if (cables) d["travel"] = travel;
        py::array_t<double> box = new_array({static_cast<py::ssize_t>(ranges.size()), py::ssize_t(3)});
        for (std::size_t i = 0; i < ranges.size(); ++i) {
          box.mutable_data()[3 * i] = ranges[i].beta_max;
          box.mutable_data()[3 * i + 1] = ranges[i].s_min;
          box.mutable_data()[3 * i + 2] = ranges[i].s_max;
        }
        d["box"] = box;
        d["samples"] = summary.samples;
        d["stopped"] = summary.stopped;
        d["stride"] = stride;
        py::array_t<long long> counts({static_cast<py::ssize_t>(ccr::kStatusCount)});
        for (int s = 0; s < ccr::kStatusCount; ++s) counts.mutable_data()[s] = summary.status_counts[std::size_t(s)];
        d["status_counts"] = counts;
        d["lo"] = py::make_tuple(summary.lo[0], summary.lo[1], summary.lo[2]);
        d["hi"] = py::make_tuple(summary.hi[0], summary.hi[1], summary.hi[2]);
        if (o.voxel > 0) {
          d["voxel"] = o.voxel;
          d["voxels"] = summary.voxels;
          d["volume"] = summary.volume;
          d["coarse_volume"] = summary.coarse_volume;
          d["corrected_volume"] = summary.corrected_volume;
          d["half_corrected_volume"] = summary.half_corrected_volume;
          d["extrapolated_volume"] = summary.extrapolated_volume;
          d["saturated"] = summary.saturated;
          d["samples_needed"] = summary.samples_needed;
          if (!summary.saturated && !summary.stopped) {
            const std::string note = unsaturated_note(summary, o.voxel);
            if (PyErr_WarnEx(PyExc_UserWarning, note.c_str(), 1) != 0) throw py::error_already_set();
          }
          py::array_t<double> conv({static_cast<py::ssize_t>(summary.convergence.size()), py::ssize_t(2)});
          for (std::size_t j = 0; j < summary.convergence.size(); ++j) {
            conv.mutable_data()[2 * j] = double(summary.convergence[j].first);
            conv.mutable_data()[2 * j + 1] = summary.convergence[j].second;
          }
          d["convergence"] = conv;
        }
        return d;
      },
      py::arg("samples"), py::kw_only(), py::arg("sampling") = "halton", py::arg("seed") = 0,
      py::arg("box") = py::none(), py::arg("voxel") = py::none(), py::arg("max_voxels") = 1L << 24,
      py::arg("density") = "parameters",
      py::arg("dexterity") = false, py::arg("cables") = false, py::arg("configurations") = false,
      py::arg("keep") = py::none(), py::arg("chunk") = 1L << 16, py::arg("threads") = py::none(),
      py::arg("progress") = py::none(),
      R"doc(Samples the workspace: `samples` configurations within the robot's limits (each
section uniform in arc length s, bending angle beta and plane angle theta; docs/workspace.md),
evaluated by the batch kernels on `threads` threads (default: every core) in chunks of `chunk`
with the GIL released, so memory stays bounded for any sample count.

sampling: 'halton' (low-discrepancy; seed shifts it), 'uniform' (seeded random) or 'grid'
(floor(samples^(1/D)) cell midpoints per sampled parameter). box: None (the limits; an
infinite beta_max or s_max raises CcrError naming it) or (n, 3) rows (beta_max [rad], s_min [m],
s_max [m]) per section. voxel [m]: the edge of the voxels whose occupancy estimates the
reachable volume (at most max_voxels occupied, else CcrError), and the same with voxels of
2 voxel, whose Richardson extrapolation corrected_volume = 2 volume - coarse_volume removes
the boundary voxels' excess once the samples fill the voxels; extrapolated_volume extrapolates
it in the samples too, from half_corrected_volume (after half of them), for the voxels not yet
reached (their volume shrinks like samples^(-1/3)); saturated says whether the samples are
enough for that (else a UserWarning naming samples_needed); docs/workspace.md gives their errors
against closed forms. density: 'parameters' (uniform in s, beta, theta) or 'volume' (each
section's s and beta by its own tip's volume element: one section's tip uniform in its solid).
dexterity: sigma_min and
manipulability sqrt(det(J J^T)) of the position Jacobian in the exponential charts'
variables, (u, v) = beta (cos theta, sin theta) [rad] and s / L0 per section, whatever the
robot's chart [m per rad, m^3 per rad^3]; cables: the largest |Delta L| [m].

Returns a dict: points (K, 3) [m, world], status (K,) int8 ()doc" PYCCR_STATUS_CODES R"doc(),
q (K, m) when configurations, sigma_min / manipulability (K,), travel (K,) [m], for K kept
samples (every stride-th, keep of them; default min(samples, 10^6)); samples (evaluated),
status_counts (6,), lo / hi (bounding box [m]), box (n, 3): the rows (beta_max [rad], s_min [m],
s_max [m]) sampled (the given box, or the limits with beta_max capped by the curvature limit
kappa_lim s_max), stopped; with voxel: voxels, volume,
coarse_volume, corrected_volume, half_corrected_volume, extrapolated_volume [m^3], saturated,
samples_needed and convergence (rows: samples so far, volume).
progress: True (a text bar on stderr) or a callable(done, total) returning None or True to go
on, False to stop. Counts (samples, keep, chunk, max_voxels) are integers up to 2^53, seed up
to 2^64 - 1. A bending range the limits leave infinite (no box) is sampled up to the
curvature limit kappa_lim s_max, with a UserWarning naming the sections and the bound.)doc");
}

}  // namespace pyccr
