#include "pipeline/figures_json.h"

#include <cmath>
#include <nlohmann/json.hpp>

namespace umf::pipeline {
namespace {

using nlohmann::json;

double rounded(double value, double step) {
  return std::round(value / step) * step;
}

json rtkSeries(const io::Session& session, const rtk::SessionRtkResult& rtk,
               const Trajectory& poses, size_t max_samples) {
  json samples = json::array();
  const size_t n = std::min(rtk.predictions.size(), poses.size());
  const size_t stride =
      std::max<size_t>(1, (n + max_samples - 1) / std::max<size_t>(1, max_samples));
  const double t0 = poses.empty() ? 0.0 : poses.front().t_s;
  for (size_t i = 0; i < n; i += stride) {
    const auto& p = rtk.predictions[i];
    if (!p.valid) continue;
    const Eigen::Vector3d sigma = p.variance.cwiseMax(0.0).cwiseSqrt();
    const double residual = (poses[i].T_world_body.translation() - p.mean).norm();
    samples.push_back({rounded(poses[i].t_s - t0, 1e-3), rounded(sigma.x(), 1e-4),
                       rounded(sigma.y(), 1e-4), rounded(sigma.z(), 1e-4), rounded(residual, 1e-4),
                       int(p.fix), p.in_gap ? 1 : 0});
  }
  return {{"session", session.info.name},
          {"id", session.info.id},
          {"columns", {"t_s", "sigma_e_m", "sigma_n_m", "sigma_u_m", "residual_m", "fix", "gap"}},
          {"samples", std::move(samples)}};
}

json rasterJson(const io::Session& a, const io::Session& b, const eval::DifferenceRaster& raster) {
  json dz = json::array();
  for (float v : raster.dz)
    dz.push_back(std::isfinite(v) ? json(int(std::lround(v * 1000.0f))) : json(nullptr));
  return {{"session_a", a.info.name}, {"session_b", b.info.name}, {"x0_m", raster.x0},
          {"y0_m", raster.y0},        {"cell_m", raster.cell_m},  {"width", raster.width},
          {"height", raster.height},  {"dz_mm", std::move(dz)}};
}

}  // namespace

eval::DifferenceRaster thinRaster(const eval::DifferenceRaster& raster, int factor) {
  if (factor <= 1) return raster;
  eval::DifferenceRaster out;
  out.width = (raster.width + factor - 1) / factor;
  out.height = (raster.height + factor - 1) / factor;
  out.x0 = raster.x0, out.y0 = raster.y0, out.cell_m = raster.cell_m * factor;
  out.dz.assign(size_t(out.width) * size_t(out.height), NAN);
  for (int row = 0; row < out.height; ++row)
    for (int col = 0; col < out.width; ++col) {
      double sum = 0.0;
      int count = 0;
      for (int r = row * factor; r < std::min(raster.height, (row + 1) * factor); ++r)
        for (int c = col * factor; c < std::min(raster.width, (col + 1) * factor); ++c)
          if (const float v = raster.at(c, r); std::isfinite(v)) sum += v, ++count;
      if (count > 0) out.dz[size_t(row) * size_t(out.width) + size_t(col)] = float(sum / count);
    }
  return out;
}

std::string reportFiguresJson(const std::vector<io::Session>& sessions, const RunResult& result,
                              const std::vector<eval::PairOverlap>& overlap,
                              const FigureLimits& limits) {
  json rtk = json::array();
  for (size_t s = 0; s < sessions.size() && s < result.rtk.size() && s < result.poses.size(); ++s)
    if (result.rtk[s].ok)
      rtk.push_back(rtkSeries(sessions[s], result.rtk[s], result.poses[s], limits.rtk_samples));
  json rasters = json::array();
  for (const auto& pair : overlap) {
    if (pair.session_a < 0 || pair.session_b < 0 || size_t(pair.session_a) >= sessions.size() ||
        size_t(pair.session_b) >= sessions.size() || pair.raster.width <= 0)
      continue;
    const int longer = std::max(pair.raster.width, pair.raster.height);
    const int factor = (longer + limits.raster_cells - 1) / std::max(1, limits.raster_cells);
    rasters.push_back(rasterJson(sessions[size_t(pair.session_a)], sessions[size_t(pair.session_b)],
                                 thinRaster(pair.raster, factor)));
  }
  return json{{"rtk", std::move(rtk)}, {"overlap_rasters", std::move(rasters)}}.dump();
}

}  // namespace umf::pipeline
