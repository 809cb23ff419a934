// The sea library refuses inputs that would give NaN or all-zero records, and its scene
// metadata file round-trips and is read strictly.
#include <gtest/gtest.h>

#include "../expect_invalid.hpp"

#include <string>

#include "mla/sea/scene_metadata.hpp"
#include "mla/sea/synthesis.hpp"

namespace mla::sea {
namespace {

template <class F>
void expect_invalid(F&& f, const std::string& fragment) {
  mla::test::expect_invalid_argument(f, fragment);
}

// Hs 1e308 overflowed m0 to NaN; periods of 1e-3 s and 1e300 s gave all-zero records.
TEST(SeaInputs, ExtremeSeaStatesAreRefused) {
  SeaState s = SeaState::reference();
  s.hs_m = 1e308;
  expect_invalid([&] { (void)JonswapSpectrum(s); }, "hs_m");
  s = SeaState::reference();
  s.period_s = 1e300;
  expect_invalid([&] { (void)JonswapSpectrum(s); }, "period_s");
  s.period_s = 1e-3;
  expect_invalid([&] { (void)JonswapSpectrum(s); }, "period_s");
}

TEST(SeaInputs, RecordsThatResolveNoWavesAreRefused) {
  Scene scene = reference_scene();
  SynthesisOptions o;
  o.duration_s = 600.0;
  o.dt_s = 0.5;
  o.reference_poses = false;
  scene.sea.period_s = 0.1;  // the peak far above the Nyquist frequency of dt 0.5 s
  expect_invalid([&] { (void)synthesize_record(scene, o, 1); }, "of the wave variance");
  scene.sea.period_s = 900.0;  // the peak below the resolution 2 pi / 600 s
  expect_invalid([&] { (void)synthesize_record(scene, o, 1); }, "of the wave variance");
  scene.sea.period_s = 9.0;  // the reference: accepted, and not zero
  const MotionRecord r = synthesize_record(scene, o, 1);
  double peak = 0.0;
  for (double v : r.eta.value) peak = std::max(peak, std::abs(v));
  EXPECT_GT(peak, 0.1);
}

TEST(SeaInputs, RecordMemoryIsKnownBeforeTheWork) {
  SynthesisOptions o;
  o.duration_s = 1.9e7;
  o.dt_s = 0.1;
  o.reference_poses = false;
  EXPECT_EQ(o.samples(), 190000000u);
  EXPECT_GT(o.memory_bytes(), std::size_t{80} * 1000 * 1000 * 1000);  // about 90 GB
  o.duration_s = 100.0;
  EXPECT_LT(o.memory_bytes(), std::size_t{1} << 20);
}

TEST(SceneMetadata, RoundTrips) {
  for (double scale : {1.0, 0.25}) {
    Scene s = reference_scene();
    s.sea.hs_m = 3.0;
    s.sea.direction_rad = 1.2;
    s.layout.lngc_heading_rad = 0.1;
    if (scale != 1.0) s = s.froude_scaled(scale);
    RecordInfo info;
    info.seed = 7;
    info.duration_s = 100.0;
    info.dt_s = 0.1;
    info.samples = 1000;
    const std::string text = scene_metadata_json(s, "reference", info);
    const Scene back = parse_scene_metadata(text, "meta.json");
    const JonswapSpectrum a(s.sea), b(back.sea);
    EXPECT_NEAR(b.hs_m(), a.hs_m(), 1e-12);
    EXPECT_NEAR(b.tp_s(), a.tp_s(), 1e-9);
    EXPECT_NEAR(b.gamma(), a.gamma(), 1e-12);
    EXPECT_NEAR(back.sea.direction_rad, s.sea.direction_rad, 1e-12);
    EXPECT_EQ(back.length_scale, s.length_scale);
    EXPECT_NEAR(back.layout.lngc_heading_rad, s.layout.lngc_heading_rad, 1e-12);
    EXPECT_LT((back.layout.lngc_origin_r - s.layout.lngc_origin_r).norm(), 1e-12);
    EXPECT_LT((back.layout.manifold_lngc - s.layout.manifold_lngc).norm(), 1e-12);
    EXPECT_LT((back.layout.arm_foot_flng - s.layout.arm_foot_flng).norm(), 1e-12);
    EXPECT_NEAR(back.flng.beam_m(), s.flng.beam_m(), 1e-9);
  }
}

TEST(SceneMetadata, IsReadStrictly) {
  const std::string good = scene_metadata_json(reference_scene(), "reference", std::nullopt);
  const auto with = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  expect_invalid([&] { (void)parse_scene_metadata(with("\"hs_m\": 2.0", "\"hs_m\": 1e308"), "m.json"); },
                 "m.json: sea_state.hs_m: = 1e+308 is out of range");
  expect_invalid([&] { (void)parse_scene_metadata(with("\"hs_m\": 2.0", "\"hs_m\": 2.0, \"hs_m\": 3.0"), "m.json"); },
                 "key 'hs_m' is given twice");
  expect_invalid([&] { (void)parse_scene_metadata(with("\"hs_m\": 2.0", "\"hs_m\": \"2\""), "m.json"); },
                 "sea_state.hs_m: expected a number, got \"2\"");
  expect_invalid([&] { (void)parse_scene_metadata(with("\"gamma\"", "\"gama\""), "m.json"); },
                 "sea_state.gamma: missing");
  expect_invalid([&] { (void)parse_scene_metadata("{", "m.json"); }, "m.json: not valid JSON");
  expect_invalid([&] { (void)read_scene_metadata("/"); }, "is a folder");
}

}  // namespace
}  // namespace mla::sea
