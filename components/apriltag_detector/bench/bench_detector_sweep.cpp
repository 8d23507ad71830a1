// SPDX-License-Identifier: Apache-2.0
// Detector settings sweep on real photographs (test/data/, reference corners) and on the
// simulator's experiment-3 views (projected true corners): tags found, corner error, time.
// Writes JSON (--out or --json, default stdout) and a summary table on stderr. This is how the defaults of
// DetectorSettings were chosen (README "How the defaults were chosen").
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include <apriltag/apriltag.h>
#include <opencv2/imgproc.hpp>

#include <mpar/renderer/camera_model.hpp>
#include <mpar/sim_rig/sim_rig.hpp>

#include "mpar/apriltag_detector/detector.hpp"
#include "photo_reference.hpp"

namespace {

using mpar::apriltag::DetectorSettings;
using namespace mpar::apriltag::testing;

struct Config {
  std::string label;
  DetectorSettings settings;
};

struct Stats {
  int expected = 0, found = 0, extra = 0;
  std::vector<double> err_ref, err_fit, ms;
  std::vector<int> found_per_image;
  std::vector<double> decimate;         ///< per image, as searched (adaptive: last repeat)
  std::vector<std::string> found_mask;  ///< per image, '1' per reference tag found, in file order
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return -1.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5)];
}

std::string label_of(const DetectorSettings& s) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "dec %.1f sigma %.1f refine %d sharp %.2f wb %d", s.quad_decimate, s.quad_sigma_px,
                s.refine_edges ? 1 : 0, s.decode_sharpening, s.min_white_black_diff);
  if (s.adaptive_decimation) {
    const std::size_t n = std::strlen(buf);
    std::snprintf(buf + n, sizeof buf - n, " adaptive ..%.0f edge %.0f", s.quad_decimate_max,
                  s.adaptive_min_tag_edge_px);
  }
  return buf;
}

// libapriltag's own defaults, read from a freshly created detector so the figure tracks the
// installed library version.
DetectorSettings libapriltag_defaults() {
  apriltag_detector_t* td = apriltag_detector_create();
  DetectorSettings s;
  s.adaptive_decimation = false;
  s.quad_decimate = td->quad_decimate;
  s.quad_sigma_px = td->quad_sigma;
  s.refine_edges = td->refine_edges;
  s.decode_sharpening = td->decode_sharpening;
  s.nthreads = td->nthreads;
  s.min_white_black_diff = td->qtp.min_white_black_diff;
  s.max_hamming = 2;  // apriltag_detector_add_family's default
  apriltag_detector_destroy(td);
  return s;
}

// A sim view: the image and the true corners of every tag fully inside it (2 px margin).
struct SimView {
  cv::Mat grey;
  std::vector<ReferenceTag> tags;
};

std::vector<SimView> sim_views(const std::string& params_dir, int frames) {
  mpar::sim_rig::SimRigOptions options;  // by member: the options grow (camera and projector timing)
  options.render_depth = false;
  auto sim = mpar::sim_rig::SimRig::from_files(params_dir + "/scene_planar_wall.yaml",
                                               params_dir + "/sim_rig_experiment3.yaml", options);
  const auto map = sim->tag_map();
  const auto& K = sim->rig().truth.rgb_camera;
  std::vector<SimView> views;
  for (int k = 0; k < frames; ++k) {
    // One frame per pose of the 54-pose sweep (dwell 0.2 s), projector dark as in the pipeline bench.
    const auto f = sim->step(0.2 * k + 0.1);
    SimView v;
    cv::cvtColor(f.image_bgr, v.grey, cv::COLOR_BGR2GRAY);
    const Eigen::Isometry3d T_camera_world = f.T_world_camera.inverse();
    for (const auto& [id, corners] : map) {
      ReferenceTag t;
      t.id = id;
      bool inside = true;
      for (int c = 0; c < 4 && inside; ++c) {
        const auto uv = mpar::render::project(K, T_camera_world * corners[static_cast<std::size_t>(c)]);
        inside = uv && uv->x() >= 2 && uv->y() >= 2 && uv->x() <= K.width - 3 && uv->y() <= K.height - 3;
        if (inside) t.corners_px[c] = {uv->x(), uv->y()};
      }
      if (inside) v.tags.push_back(t);
    }
    views.push_back(std::move(v));
  }
  return views;
}

// Runs `config` on every image `repeats` times; error against the given corners and, when
// `fit` is set, against the edge-fitted corners.
Stats run(const Config& config, const std::vector<cv::Mat>& images, const std::vector<std::vector<ReferenceTag>>& refs,
          const std::vector<std::vector<ReferenceTag>>* fit, int repeats) {
  mpar::apriltag::Detector detector(config.settings);
  Stats st;
  for (std::size_t i = 0; i < images.size(); ++i) {
    mpar::apriltag::DetectResult r;
    std::vector<double> ms;
    for (int k = 0; k < repeats; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      r = detector.detect(images[i], "mono8");
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    st.ms.push_back(percentile(ms, 0.5));
    st.decimate.push_back(r.quad_decimate);
    const MatchResult m = match_to_reference(r.detections, refs[i]);
    st.expected += m.reference_tags;
    st.found += m.matched;
    st.extra += m.unmatched_detections;
    st.found_per_image.push_back(m.matched);
    std::string mask;
    for (bool f : m.reference_found) mask += f ? '1' : '0';
    st.found_mask.push_back(mask);
    st.err_ref.insert(st.err_ref.end(), m.corner_err_px.begin(), m.corner_err_px.end());
    if (fit != nullptr) {
      const MatchResult mf = match_to_reference(r.detections, (*fit)[i]);
      st.err_fit.insert(st.err_fit.end(), mf.corner_err_px.begin(), mf.corner_err_px.end());
    }
  }
  return st;
}

void json_stats(std::FILE* out, const Stats& st, bool config_adaptive) {
  std::fprintf(out, "\"expected\": %d, \"found\": %d, \"extra\": %d, \"found_per_image\": [", st.expected, st.found,
               st.extra);
  for (std::size_t i = 0; i < st.found_per_image.size(); ++i)
    std::fprintf(out, "%s%d", i ? ", " : "", st.found_per_image[i]);
  std::fprintf(out, "]");
  if (st.found_mask.size() <= 3) {  // per-tag flags for the photos only (the sim has 54 views)
    std::fprintf(out, ", \"found_mask\": [");
    for (std::size_t i = 0; i < st.found_mask.size(); ++i)
      std::fprintf(out, "%s\"%s\"", i ? ", " : "", st.found_mask[i].c_str());
    std::fprintf(out, "]");
  }
  if (config_adaptive) {
    std::fprintf(out, ", \"decimate_per_image\": [");
    for (std::size_t i = 0; i < st.decimate.size(); ++i) std::fprintf(out, "%s%.1f", i ? ", " : "", st.decimate[i]);
    std::fprintf(out, "]");
  }
  std::fprintf(out,
               ", \"corner_err_px\": {\"median\": %.4f, \"p95\": %.4f, \"max\": %.4f}, "
               "\"ms_per_image\": {\"median\": %.3f, \"max\": %.3f}",
               percentile(st.err_ref, 0.5), percentile(st.err_ref, 0.95), percentile(st.err_ref, 1.0),
               percentile(st.ms, 0.5), percentile(st.ms, 1.0));
  if (!st.err_fit.empty()) {
    std::fprintf(out, ", \"corner_err_vs_edge_fit_px\": {\"median\": %.4f, \"p95\": %.4f, \"max\": %.4f}",
                 percentile(st.err_fit, 0.5), percentile(st.err_fit, 0.95), percentile(st.err_fit, 1.0));
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string out_path, data_dir = MPAR_APRILTAG_DATA_DIR, params_dir = MPAR_PARAMS_DIR;
  int repeats = 5, sim_frames = 54;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* name) -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", name);
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--out" || a == "--json")
      out_path = value("--out");
    else if (a == "--repeats")
      repeats = std::max(1, std::atoi(value("--repeats").c_str()));
    else if (a == "--sim-frames")
      sim_frames = std::clamp(std::atoi(value("--sim-frames").c_str()), 0, 54);
    else if (a == "--data")
      data_dir = value("--data");
    else if (a == "--params")
      params_dir = value("--params");
    else {
      std::fprintf(
          stderr, "usage: %s [--out|--json FILE.json] [--repeats N] [--sim-frames 0..54] [--data DIR] [--params DIR]\n",
          argv[0]);
      return 2;
    }
  }

  std::vector<cv::Mat> photos;
  std::vector<std::vector<ReferenceTag>> photo_refs, photo_fit;
  std::vector<std::string> photo_names;
  std::vector<int> edge_fitted;
  for (const auto& name : reference_photo_names()) {
    const ReferencePhoto p = load_reference_photo(data_dir, name);
    photos.push_back(p.grey);
    photo_refs.push_back(p.tags);
    photo_names.push_back(name);
    // Only tags whose four edges could be fitted take part in the edge-fit comparison.
    std::vector<ReferenceTag> fitted;
    for (const auto& t : p.tags) {
      ReferenceTag f = t;
      if (edge_fit_corners(p.grey, t.corners_px, f.corners_px)) fitted.push_back(f);
    }
    edge_fitted.push_back(static_cast<int>(fitted.size()));
    photo_fit.push_back(fitted);
  }
  std::fprintf(stderr, "rendering %d sim views...\n", sim_frames);
  const auto views = sim_views(params_dir, sim_frames);
  std::vector<cv::Mat> sim_images;
  std::vector<std::vector<ReferenceTag>> sim_refs;
  for (const auto& v : views) {
    sim_images.push_back(v.grey);
    sim_refs.push_back(v.tags);
  }

  std::vector<Config> configs;
  configs.push_back({"mpar defaults", DetectorSettings{}});
  DetectorSettings old_defaults;  // before issue 11
  old_defaults.quad_decimate = 2.0;
  old_defaults.quad_sigma_px = 0.8;
  old_defaults.min_white_black_diff = 5;
  old_defaults.adaptive_decimation = false;
  configs.push_back({"previous mpar defaults", old_defaults});
  configs.push_back({"libapriltag defaults", libapriltag_defaults()});
  // Adaptive decimation is stateful: each photo is run as a still sequence of `repeats` frames
  // (figures from the last), the sim views as the 54-pose sequence in order.
  for (double max_dec : {2.0, 3.0}) {
    for (double edge : {16.0, 24.0}) {
      DetectorSettings s;
      s.adaptive_decimation = true;
      s.quad_decimate = 1.0;
      s.quad_decimate_max = max_dec;
      s.adaptive_min_tag_edge_px = edge;
      configs.push_back({"adaptive", s});
    }
  }
  DetectorSettings fixed1;
  fixed1.adaptive_decimation = false;
  configs.push_back({"defaults without adaptive", fixed1});
  for (double dec : {1.0, 1.5, 2.0, 3.0})
    for (double sigma : {0.0, 0.4, 0.8})
      for (bool refine : {false, true})
        for (double sharp : {0.0, 0.25}) {
          DetectorSettings s;
          s.adaptive_decimation = false;
          s.min_white_black_diff = 5;  // libapriltag's, so the grid isolates the four settings
          s.quad_decimate = dec;
          s.quad_sigma_px = sigma;
          s.refine_edges = refine;
          s.decode_sharpening = sharp;
          configs.push_back({"sweep", s});
        }

  // Contrast threshold of the quad search, against sensor noise without blurring small tags.
  for (double dec : {1.0, 2.0})
    for (int diff : {10, 20, 30}) {
      DetectorSettings s;
      s.adaptive_decimation = false;
      s.quad_decimate = dec;
      s.quad_sigma_px = 0.0;
      s.min_white_black_diff = diff;
      configs.push_back({"contrast", s});
    }

  std::FILE* out = out_path.empty() ? stdout : std::fopen(out_path.c_str(), "w");
  if (out == nullptr) {
    std::fprintf(stderr, "cannot write %s\n", out_path.c_str());
    return 1;
  }
  std::fprintf(out, "{\n\"bench\": \"bench_apriltag_detector_sweep\", \"repeats\": %d,\n\"photos\": [", repeats);
  for (std::size_t i = 0; i < photo_names.size(); ++i) {
    std::fprintf(out,
                 "%s{\"name\": \"%s\", \"width\": %d, \"height\": %d, \"reference_tags\": %zu, \"edge_fitted_tags\": "
                 "%d, \"tag_edge_px\": [",
                 i ? ", " : "", photo_names[i].c_str(), photos[i].cols, photos[i].rows, photo_refs[i].size(),
                 edge_fitted[i]);
    for (std::size_t t = 0; t < photo_refs[i].size(); ++t)
      std::fprintf(out, "%s%.1f", t ? ", " : "", shortest_edge_px(photo_refs[i][t].corners_px));
    std::fprintf(out, "]}");
  }
  std::fprintf(out,
               "],\n\"sim\": {\"views\": %zu, \"image\": \"1280x720 experiment-3 sweep, projector dark\", "
               "\"smallest_tag_edge_px\": [",
               views.size());
  for (std::size_t i = 0; i < views.size(); ++i) {
    double smallest = 1e9;
    for (const auto& t : views[i].tags) smallest = std::min(smallest, shortest_edge_px(t.corners_px));
    std::fprintf(out, "%s%.1f", i ? ", " : "", smallest);
  }
  std::fprintf(out, "]},\n\"configs\": [\n");
  std::fprintf(stderr, "%-44s | %-28s | %-28s\n", "", "photos: found/ref err med/max ms",
               "sim: found/exp err med/p95 ms");
  for (std::size_t c = 0; c < configs.size(); ++c) {
    const Config& cfg = configs[c];
    const Stats ph = run(cfg, photos, photo_refs, &photo_fit, repeats);
    const Stats sm = run(cfg, sim_images, sim_refs, nullptr, 1);
    const DetectorSettings& s = cfg.settings;
    std::fprintf(out,
                 "%s{\"name\": \"%s\", \"quad_decimate\": %.2f, \"quad_sigma_px\": %.2f, \"refine_edges\": %s, "
                 "\"decode_sharpening\": %.2f, \"min_white_black_diff\": %d, \"max_hamming\": %d, \"nthreads\": %d, "
                 "\"adaptive_decimation\": %s, \"quad_decimate_max\": %.1f, \"adaptive_min_tag_edge_px\": %.1f,\n  "
                 "\"photos\": {",
                 c ? ",\n" : "", cfg.label.c_str(), s.quad_decimate, s.quad_sigma_px, s.refine_edges ? "true" : "false",
                 s.decode_sharpening, s.min_white_black_diff, s.max_hamming, s.nthreads,
                 s.adaptive_decimation ? "true" : "false", s.quad_decimate_max, s.adaptive_min_tag_edge_px);
    json_stats(out, ph, s.adaptive_decimation);
    std::fprintf(out, "},\n  \"sim\": {");
    json_stats(out, sm, s.adaptive_decimation);
    std::fprintf(out, "}}");
    std::fprintf(stderr, "%-44s | %2d/%2d +%d %.2f/%.2f %5.2f | %4d/%4d %.3f/%.3f %5.2f\n",
                 (cfg.label == "sweep" || cfg.label == "contrast" || cfg.label == "adaptive"
                      ? label_of(s)
                      : cfg.label + " (" + label_of(s) + ")")
                     .c_str(),
                 ph.found, ph.expected, ph.extra, percentile(ph.err_ref, 0.5), percentile(ph.err_ref, 1.0),
                 percentile(ph.ms, 0.5), sm.found, sm.expected, percentile(sm.err_ref, 0.5),
                 percentile(sm.err_ref, 0.95), percentile(sm.ms, 0.5));
  }
  std::fprintf(out, "\n],\n\"windowed\": [\n");
  // Windowed against full-frame detection on the sim views: each view searched whole, then in
  // windows around its own tags predicted 3 px right and 2 px up (a prediction error), both
  // scored against the projected truth.
  std::fprintf(stderr, "\nsim views, windows around the tags (predicted +3/-2 px) vs the full frame:\n");
  const std::vector<std::pair<std::string, DetectorSettings>> window_configs{
      {"sim_planar.yaml (decimate 2, sigma 0.8, contrast 5)", old_defaults}, {"defaults without adaptive", fixed1}};
  for (std::size_t c = 0; c < window_configs.size(); ++c) {
    DetectorSettings ws = window_configs[c].second;
    ws.window.full_frame_every_n = 0;
    ws.window.max_window_fraction = 1.0;
    mpar::apriltag::Detector full(window_configs[c].second), windowed(ws);
    std::vector<double> full_ms, windowed_ms, full_err, windowed_err, diff_px;
    int full_found = 0, windowed_found = 0, expected = 0, not_windowed = 0;
    for (std::size_t i = 0; i < sim_images.size(); ++i) {
      auto t0 = std::chrono::steady_clock::now();
      const auto f = full.detect(sim_images[i], "mono8");
      full_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      std::vector<mpar::apriltag::PredictedTag> predicted;
      for (const auto& d : f.detections) {
        mpar::apriltag::PredictedTag p;
        p.id = d.id;
        p.corners_px = d.corners_px;
        for (auto& q : p.corners_px) q += cv::Point2d(3.0, -2.0);
        predicted.push_back(p);
      }
      t0 = std::chrono::steady_clock::now();
      const auto w = windowed.detect(sim_images[i], "mono8", predicted);
      windowed_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      if (w.mode != mpar::apriltag::DetectMode::windowed) ++not_windowed;
      const MatchResult mf = match_to_reference(f.detections, sim_refs[i]);
      const MatchResult mw = match_to_reference(w.detections, sim_refs[i]);
      expected += mf.reference_tags;
      full_found += mf.matched;
      windowed_found += mw.matched;
      full_err.insert(full_err.end(), mf.corner_err_px.begin(), mf.corner_err_px.end());
      windowed_err.insert(windowed_err.end(), mw.corner_err_px.begin(), mw.corner_err_px.end());
      for (const auto& d : w.detections)
        for (const auto& e : f.detections)
          if (e.id == d.id)
            for (int k = 0; k < 4; ++k) diff_px.push_back(cv::norm(d.corners_px[k] - e.corners_px[k]));
    }
    std::fprintf(out,
                 "%s{\"name\": \"%s\", \"views\": %zu, \"expected\": %d, \"full_found\": %d, "
                 "\"windowed_found\": %d, \"frames_not_windowed\": %d, \"full_ms_median\": %.3f, "
                 "\"windowed_ms_median\": %.3f, \"full_err_px_median\": %.4f, \"windowed_err_px_median\": %.4f, "
                 "\"full_err_px_p95\": %.4f, \"windowed_err_px_p95\": %.4f, \"corner_diff_px_median\": %.6f, "
                 "\"corner_diff_px_max\": %.4f}",
                 c ? ",\n" : "", window_configs[c].first.c_str(), sim_images.size(), expected, full_found,
                 windowed_found, not_windowed, percentile(full_ms, 0.5), percentile(windowed_ms, 0.5),
                 percentile(full_err, 0.5), percentile(windowed_err, 0.5), percentile(full_err, 0.95),
                 percentile(windowed_err, 0.95), percentile(diff_px, 0.5), percentile(diff_px, 1.0));
    std::fprintf(stderr,
                 "%-52s found %d/%d full, %d windowed (%d frames not windowed); ms %.2f -> %.2f; err med %.4f -> %.4f, "
                 "p95 %.4f -> %.4f px; windowed - full corner median %.6f, max %.4f px\n",
                 window_configs[c].first.c_str(), full_found, expected, windowed_found, not_windowed,
                 percentile(full_ms, 0.5), percentile(windowed_ms, 0.5), percentile(full_err, 0.5),
                 percentile(windowed_err, 0.5), percentile(full_err, 0.95), percentile(windowed_err, 0.95),
                 percentile(diff_px, 0.5), percentile(diff_px, 1.0));
  }
  std::fprintf(out, "\n]\n}\n");
  if (out != stdout) std::fclose(out);
  return 0;
}
