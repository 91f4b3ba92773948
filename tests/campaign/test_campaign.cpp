// fcs_campaign: random streams, runs against fcs-sim's loop, independence of threads and shards, the
// worst-run trees and the summary's statistics.
#include "campaign_test_support.hpp"
#include "fcs/campaign/campaign.hpp"
#include "fcs/campaign/outputs.hpp"
#include "fcs/campaign/random.hpp"
#include "fcs/campaign/runner.hpp"
#include "fcs/campaign/sample.hpp"
#include "fcs/campaign/scenario_tree.hpp"
#include "fcs/config/loader.hpp"
#include "fcs/config/services.hpp"
#include "fcs/io/metrics_json.hpp"
#include "fcs/loop/fly.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

namespace fcs::campaign {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

// Every file under a and b, with the same relative paths and the same bytes.
void expect_same_tree(const fs::path& a, const fs::path& b) {
  std::vector<std::string> fa, fb;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (e.is_regular_file()) fa.push_back(fs::relative(e.path(), a).string());
  }
  for (const auto& e : fs::recursive_directory_iterator(b)) {
    if (e.is_regular_file()) fb.push_back(fs::relative(e.path(), b).string());
  }
  std::sort(fa.begin(), fa.end());
  std::sort(fb.begin(), fb.end());
  ASSERT_EQ(fa, fb);
  for (const auto& f : fa) EXPECT_EQ(read_text(a / f), read_text(b / f)) << f;
}

// What fcs-sim does with a scenario: the loop and the metrics accumulator.
RunMetrics fly_like_fcs_sim(const Scenario& s) { return fly(s, test::shipped_settings()).metrics; }

// ---- random streams

TEST(CampaignRandom, AStreamIsAFunctionOfSeedRunAndNameAlone) {
  RandomStream a(7, 3, "actuator.slope"), b(7, 3, "actuator.slope");
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.next(), b.next());
  const std::uint64_t first = RandomStream(7, 3, "actuator.slope").next();
  EXPECT_NE(first, RandomStream(8, 3, "actuator.slope").next());
  EXPECT_NE(first, RandomStream(7, 4, "actuator.slope").next());
  EXPECT_NE(first, RandomStream(7, 3, "actuator.slope2").next());
}

// The streams are part of a campaign's definition: changing them changes every campaign's runs.
TEST(CampaignRandom, StreamValuesAreFixed) {
  EXPECT_EQ(mix64(0), 0xE220A8397B1DCDAFull);      // SplitMix64's first output for state 0 (published value)
  EXPECT_EQ(fnv1a64("a"), 0xAF63DC4C8601EC8Cull);  // FNV-1a 64 test vector
  // Computed independently (Python, the same definition).
  RandomStream r(1, 0, "actuator.slope");
  EXPECT_EQ(r.next(), 0x46BBE2F8612F8A8Bull);
  EXPECT_EQ(r.uniform01(), 0x1.5f90d61949fffp-1);
}

TEST(CampaignRandom, UniformStaysInItsBoundsWithItsMean) {
  RandomStream r(11, 0, "u");
  double sum = 0.0, lo = 1e9, hi = -1e9;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double v = draw_uniform(r, 2.0, 5.0);
    sum += v;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  EXPECT_GE(lo, 2.0);
  EXPECT_LE(hi, 5.0);
  EXPECT_LT(lo, 2.01);
  EXPECT_GT(hi, 4.99);
  EXPECT_NEAR(sum / n, 3.5, 0.03);  // sigma of the mean: 0.87 / sqrt(n) = 0.006
}

TEST(CampaignRandom, TruncatedNormalHasTheTruncatedMoments) {
  // Wide bounds: the normal's own mean and variance.
  RandomStream r(12, 0, "n");
  const int n = 20000;
  double sum = 0.0, sum_sq = 0.0;
  for (int i = 0; i < n; ++i) {
    const double v = draw_truncated_normal(r, 1.0, 0.5, -10.0, 10.0);
    sum += v;
    sum_sq += v * v;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 1.0, 0.02);
  EXPECT_NEAR(sum_sq / n - mean * mean, 0.25, 0.01);
  // Cut at [0, 1.5] = [-2, +1] sigma: mean + sigma (phi(a) - phi(b)) / (Phi(b) - Phi(a)).
  auto phi = [](double z) { return std::exp(-0.5 * z * z) / std::sqrt(2.0 * kPi); };
  const double mass = normal_mass(1.0, 0.5, 0.0, 1.5);
  EXPECT_NEAR(mass, 0.8186, 1e-4);
  const double expected = 1.0 + 0.5 * (phi(-2.0) - phi(1.0)) / mass;
  RandomStream t(13, 0, "t");
  double tsum = 0.0, tlo = 1e9, thi = -1e9;
  for (int i = 0; i < n; ++i) {
    const double v = draw_truncated_normal(t, 1.0, 0.5, 0.0, 1.5);
    tsum += v;
    tlo = std::min(tlo, v);
    thi = std::max(thi, v);
  }
  EXPECT_GE(tlo, 0.0);
  EXPECT_LE(thi, 1.5);
  EXPECT_NEAR(tsum / n, expected, 0.01);
}

TEST(CampaignRandom, ChoiceFollowsItsWeights) {
  RandomStream r(14, 0, "c");
  std::array<int, 3> count{};
  const int n = 40000;
  for (int i = 0; i < n; ++i) ++count[draw_choice(r, {1.0, 2.0, 1.0})];
  EXPECT_NEAR(count[0] / double(n), 0.25, 0.01);
  EXPECT_NEAR(count[1] / double(n), 0.50, 0.01);
  EXPECT_NEAR(count[2] / double(n), 0.25, 0.01);
}

// ---- runs

class CampaignRuns : public ::testing::Test {
 protected:
  test::ConfigCopy config_{"campaign"};
  test::TempDir out_{"campaign_out"};
};

TEST_F(CampaignRuns, ZeroDispersionReproducesFcsSim) {
  const Campaign c = load_campaign(config_.campaign("ci-nominal"));
  ASSERT_EQ(c.variants.size(), 2u);
  const std::string scenarios[2] = {"paper-deadzone", "paper-deadzone-baseline"};
  RunMetrics direct[2];
  for (int v = 0; v < 2; ++v) {
    direct[v] =
        fly_like_fcs_sim(config::load_scenario((config_.path() / "scenarios" / (scenarios[v] + ".yaml")).string()));
  }
  for (std::int64_t run = 0; run < 2; ++run) {
    const RunResult r = fly_run(c, 5, run);
    for (int v = 0; v < 2; ++v) {
      ASSERT_TRUE(r.variants[static_cast<std::size_t>(v)].error.empty())
          << r.variants[static_cast<std::size_t>(v)].error;
      EXPECT_EQ(io::metrics_to_json(r.variants[static_cast<std::size_t>(v)].metrics, "x"),
                io::metrics_to_json(direct[v], "x"))
          << "run " << run << ", " << scenarios[v];
    }
  }
}

TEST_F(CampaignRuns, ARunDependsOnSeedAndIndexOnly) {
  const Campaign c = load_campaign(config_.campaign("ci-deadzone"));
  const auto all = fly_runs(c, 21, 0, 6, 2);
  const RunResult alone = fly_run(c, 21, 4);
  EXPECT_EQ(runs_table(c, {alone}).rows[0], runs_table(c, {all[4]}).rows[0]);
  EXPECT_NE(runs_table(c, {fly_run(c, 22, 4)}).rows[0], runs_table(c, {alone}).rows[0]);
}

TEST_F(CampaignRuns, ThreadsAndShardsDoNotChangeTheOutputs) {
  const Campaign c = load_campaign(config_.campaign("ci-deadzone"));
  const std::int64_t runs = 12;
  const std::uint64_t seed = 9;
  auto info_for = [&](int index, int count) {
    ShardInfo s;
    s.campaign = c.name;
    s.campaign_file = c.source_file;
    s.fingerprint = c.fingerprint;
    s.seed = seed;
    s.runs = runs;
    s.index = index;
    s.count = count;
    std::tie(s.first, s.last) = shard_range(runs, index, count);
    return s;
  };
  const fs::path one = out_.path() / "one", two = out_.path() / "two", merged = out_.path() / "merged";
  fs::create_directories(one);
  fs::create_directories(two);
  write_shard_outputs(one.string(), c, info_for(0, 1), fly_runs(c, seed, 0, runs, 1));
  write_shard_outputs(two.string(), c, info_for(0, 1), fly_runs(c, seed, 0, runs, 2));
  write_summary(one.string(), c, info_for(0, 1));
  write_summary(two.string(), c, info_for(0, 1));
  expect_same_tree(one, two);

  std::vector<std::string> shards;
  for (int i = 0; i < 3; ++i) {
    const fs::path d = out_.path() / ("shard" + std::to_string(i));
    fs::create_directories(d);
    const ShardInfo s = info_for(i, 3);
    write_shard_outputs(d.string(), c, s, fly_runs(c, seed, s.first, s.last, 2));
    shards.push_back(d.string());
  }
  std::reverse(shards.begin(), shards.end());  // any order
  const ShardInfo whole = merge_shards(shards, merged.string());
  write_summary(merged.string(), c, whole);
  expect_same_tree(one, merged);
  EXPECT_EQ(read_text(one / "shard.json"), read_text(merged / "shard.json"));
}

TEST_F(CampaignRuns, MergeRefusesShardsThatDoNotMakeOneCampaign) {
  const Campaign c = load_campaign(config_.campaign("ci-backlash"));
  auto shard = [&](const std::string& name, std::uint64_t seed, int index, int count) {
    ShardInfo s;
    s.campaign = c.name;
    s.campaign_file = c.source_file;
    s.fingerprint = c.fingerprint;
    s.seed = seed;
    s.runs = 4;
    s.index = index;
    s.count = count;
    std::tie(s.first, s.last) = shard_range(4, index, count);
    const fs::path d = out_.path() / name;
    fs::create_directories(d);
    write_shard_outputs(d.string(), c, s, fly_runs(c, seed, s.first, s.last, 1));
    return d.string();
  };
  const std::string a0 = shard("a0", 1, 0, 2), a1 = shard("a1", 1, 1, 2), b1 = shard("b1", 2, 1, 2);
  const std::string merged = (out_.path() / "m").string();
  auto message = [&](const std::vector<std::string>& dirs) {
    try {
      merge_shards(dirs, merged);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("merged");
  };
  EXPECT_EQ(message({a0, b1}), "merge: " + b1 + " is a shard of another campaign run (seed 2, " + a0 + " has 1)");
  EXPECT_EQ(message({a0}), "merge: shard 1/2 is missing or repeated (shards given: 0)");
  EXPECT_EQ(message({a0, a0}), "merge: shard 1/2 is missing or repeated (shards given: 0, 0)");
  EXPECT_EQ(message({a1, a0}), "merged");
  const std::string none = (out_.path() / "no-such-shard").string(), empty = (out_.path() / "empty").string();
  fs::create_directories(empty);
  EXPECT_EQ(message({a0, none}), "merge: " + none + ": no such directory (a shard's --out)");
  EXPECT_EQ(message({empty, a1}), "merge: " + empty + "/shard.json: missing (" + empty +
                                      " is not the output of fcs-campaign --shard, or that run did not finish)");
}

TEST_F(CampaignRuns, SamplesKeepToTheirDistributions) {
  const Campaign c = load_campaign(config_.campaign("ci-deadzone"));
  for (std::int64_t run = 0; run < 200; ++run) {
    const Sample s = draw_sample(c, 3, run);
    std::string type;
    for (std::size_t i = 0; i < c.parameters.size(); ++i) {
      const Parameter& p = c.parameters[i];
      const Value& v = s.values[i];
      if (p.fault == 0 && p.fault_key == "type") type = v.name;
      if (p.fault == 0 && type.size() && p.fault_key != "type") {
        EXPECT_EQ(v.kind == Value::Kind::kNone, !fault_key_applies(p.fault_key, *fault_type_from_name(type)))
            << p.name << " of a " << type << " fault";
      }
      if (v.kind != Value::Kind::kNumber) continue;
      const Distribution& d = p.distribution;
      if (d.kind == DistributionKind::kChoice) {
        EXPECT_NE(std::find(d.values.begin(), d.values.end(), v.number), d.values.end()) << p.name;
      } else {
        EXPECT_GE(v.number, d.min) << p.name;
        EXPECT_LE(v.number, d.max) << p.name;
      }
    }
  }
}

// Loading a written tree gives the scenario the campaign flew, bit for bit, for every kind of dispersion.
TEST_F(CampaignRuns, AWrittenTreeLoadsAsTheScenarioFlown) {
  for (const char* name :
       {"ci-deadzone", "ci-backlash", "deadzone", "backlash", "none", "faults-allocators", "ci-fdir", "fdir-faults"}) {
    const Campaign c = load_campaign(config_.campaign(name));
    for (std::int64_t run = 0; run < 6; ++run) {
      const Sample sample = draw_sample(c, 17, run);
      for (std::size_t v = 0; v < c.variants.size(); ++v) {
        SCOPED_TRACE(std::string(name) + " run " + std::to_string(run) + " variant " + c.variants[v].name);
        const fs::path dir = out_.path() / name / run_label(run) / c.variants[v].name;
        const std::string file = write_scenario_tree(c, sample, v, dir.string());
        test::expect_same_scenario(config::load_scenario(file), scenario_for(c, sample, v));
        EXPECT_NO_THROW(config::load_services_config((dir / "services.yaml").string()));
      }
    }
  }
}

// The summary's statistics, worst lists and departures, recomputed from runs.csv here.
TEST_F(CampaignRuns, SummaryAgreesWithRunsCsv) {
  const Campaign c = load_campaign(config_.campaign("ci-deadzone"));
  const std::int64_t runs = 16;
  ShardInfo info;
  info.campaign = c.name;
  info.campaign_file = c.source_file;
  info.fingerprint = c.fingerprint;
  info.seed = 4;
  info.runs = runs;
  info.last = runs;
  write_shard_outputs(out_.path().string(), c, info, fly_runs(c, 4, 0, runs, 2));
  write_summary(out_.path().string(), c, info);
  const RunsTable t = read_runs_csv((out_.path() / "runs.csv").string());
  const YAML::Node summary = YAML::LoadFile((out_.path() / "summary.json").string());
  auto col = [&](const std::string& name) {
    const auto at = std::find(t.header.begin(), t.header.end(), name);
    EXPECT_NE(at, t.header.end()) << name;
    return static_cast<std::size_t>(at - t.header.begin());
  };
  for (const Variant& v : c.variants) {
    const YAML::Node pv = summary["per_variant"][v.name];
    for (const std::string metric : {"rms.alpha_deg", "max_abs.p_deg_s"}) {
      std::vector<double> values;
      for (const auto& row : t.rows) values.push_back(std::stod(row[col(v.name + "." + metric)]));
      double sum = 0.0;
      for (const double x : values) sum += x;
      std::vector<double> sorted = values;
      std::sort(sorted.begin(), sorted.end());
      const YAML::Node s = pv["metrics"][metric];
      EXPECT_EQ(s["mean"].as<double>(), sum / static_cast<double>(runs)) << metric;
      EXPECT_EQ(s["p50"].as<double>(), sorted[7]) << metric;   // nearest rank: ceil(0.50 * 16) = 8th
      EXPECT_EQ(s["p95"].as<double>(), sorted[15]) << metric;  // ceil(0.95 * 16) = 16th
      EXPECT_EQ(s["max"].as<double>(), sorted[15]) << metric;
    }
    // Worst by rms.alpha_deg: the largest first, each pointing at its tree.
    const YAML::Node worst = pv["worst"]["rms.alpha_deg"];
    ASSERT_EQ(worst.size(), 2u);
    std::vector<double> values;
    for (const auto& row : t.rows) values.push_back(std::stod(row[col(v.name + ".rms.alpha_deg")]));
    const auto max_at = std::max_element(values.begin(), values.end()) - values.begin();
    EXPECT_EQ(worst[0]["run"].as<std::int64_t>(), max_at);
    EXPECT_GE(worst[0]["value"].as<double>(), worst[1]["value"].as<double>());
    EXPECT_TRUE(fs::exists(out_.path() / worst[0]["scenario"].as<std::string>()));
    // Departed: unbounded, or an error beyond the campaign's limits.
    std::size_t departed_n = 0;
    for (const auto& row : t.rows) {
      const bool out = row[col(v.name + ".bounded")] != "true" ||
                       std::stod(row[col(v.name + ".max_abs.alpha_deg")]) > c.departure.max_abs_alpha_deg ||
                       std::stod(row[col(v.name + ".max_abs.beta_deg")]) > c.departure.max_abs_beta_deg ||
                       std::stod(row[col(v.name + ".max_abs.p_deg_s")]) > c.departure.max_abs_p_deg_s;
      departed_n += out ? 1 : 0;
    }
    EXPECT_EQ(pv["departed_fraction"].as<double>(), static_cast<double>(departed_n) / static_cast<double>(runs));
  }
  // Paired: baseline minus adaptive_nn, run by run.
  const YAML::Node p = summary["paired"]["baseline"]["metrics"]["rms.beta_deg"];
  std::size_t lower = 0;
  for (const auto& row : t.rows) {
    lower += std::stod(row[col("adaptive_nn.rms.beta_deg")]) < std::stod(row[col("baseline.rms.beta_deg")]) ? 1 : 0;
  }
  EXPECT_EQ(p["reference_lower_fraction"].as<double>(), static_cast<double>(lower) / static_cast<double>(runs));
}

// A worst run's tree, flown as fcs-sim flies a scenario, gives the campaign's row.
TEST_F(CampaignRuns, AWorstRunReflownGivesTheCampaignsNumbers) {
  const Campaign c = load_campaign(config_.campaign("ci-backlash"));
  ShardInfo info;
  info.campaign = c.name;
  info.campaign_file = c.source_file;
  info.fingerprint = c.fingerprint;
  info.seed = 6;
  info.runs = 8;
  info.last = 8;
  write_shard_outputs(out_.path().string(), c, info, fly_runs(c, 6, 0, 8, 2));
  write_summary(out_.path().string(), c, info);
  const RunsTable t = read_runs_csv((out_.path() / "runs.csv").string());
  const YAML::Node summary = YAML::LoadFile((out_.path() / "summary.json").string());
  int checked = 0;
  for (const Variant& v : c.variants) {
    for (const YAML::Node& w : summary["per_variant"][v.name]["worst"]["allocation_error_rms"]) {
      const Scenario s = config::load_scenario((out_.path() / w["scenario"].as<std::string>()).string());
      const RunMetrics m = fly_like_fcs_sim(s);
      const auto& row = t.rows[w["run"].as<std::size_t>()];
      for (std::size_t f = 0; f < metric_fields().size(); ++f) {
        const std::string name = v.name + "." + metric_fields()[f].name;
        const auto at = static_cast<std::size_t>(std::find(t.header.begin(), t.header.end(), name) - t.header.begin());
        const std::string& cell = row[at];
        const double expected = cell == "true" ? 1.0 : cell == "false" ? 0.0 : std::stod(cell);
        EXPECT_TRUE(test::same_bits(metric_value(m, f), expected)) << name << " run " << row[0];
      }
      ++checked;
    }
  }
  EXPECT_EQ(checked, 6);
}

}  // namespace
}  // namespace fcs::campaign
