// The campaign file kind of the config schema (config/campaigns/*.yaml): validated by the schema's
// validator like every config file, read into the Campaign through the keys' bindings; the
// dispersions and the drawn faults are read by the campaign loader's rules (campaign_loader.cpp).
#include "fcs/campaign/campaign.hpp"
#include "fcs/config/loader.hpp"
#include "table.hpp"

namespace fcs::campaign {

namespace {

using config::detail::field;
using config::detail::preset_into;
using config::schema::FileKind;
using config::schema::FileSchema;
using config::schema::Key;
using config::schema::Op;
using config::schema::Type;
namespace table = config::schema::table;

std::vector<std::string> real_metrics() {
  std::vector<std::string> out;
  for (const MetricField& f : metric_fields()) {
    if (f.kind == MetricKind::kReal) out.push_back(f.name);
  }
  return out;
}

std::string joined(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& i : items) out += (out.empty() ? "" : ", ") + i;
  return out;
}

// A drawn fault's keys are the scenario's fault keys (but the id, which the campaign gives), each
// a distribution in the scenario key's unit: a choice among its names for surface, type,
// direction and mode.
std::vector<Key> fault_keys() {
  const FileSchema& scenario = config::schema::file_schema(FileKind::kScenario);
  std::vector<Key> out;
  out.push_back(table::list("faults", "a list of fault dispersions {surface, type, at_s, ...} (or [])",
                            "a mapping {surface, type, at_s, ...}")
                    .optional()
                    .means("faults drawn per run, added to the base scenario's"));
  for (const Key* k : config::detail::children(scenario, "faults[]")) {
    const std::string leaf = config::schema::leaf_name(k->path);
    if (leaf == "id") continue;
    Key d = table::distribution("faults[]." + leaf, k->type == Type::kEnum ? k->values : std::vector<std::string>{},
                                k->unit);
    if (leaf != "surface" && leaf != "type" && leaf != "at_s") d.optional();
    d.means("drawn per run, as the scenario key faults[]." + leaf + ": " + k->meaning);
    out.push_back(std::move(d));
  }
  return out;
}

// A variant's preset: the file loaded into its config, its name and path kept.
template <class Config>
config::detail::PresetSpec<Campaign, Config> variant_preset(FileKind kind, Config Variant::*config,
                                                            std::string Variant::*name, std::string Variant::*file,
                                                            Config (*load)(const std::string&)) {
  const auto v = field(&Campaign::variants).entry(0);
  return preset_into<Campaign, Config>(kind, v.then(config),
                                       [load](const std::string& path, const std::string&) { return load(path); })
      .named(v.then(name))
      .located(v.then(file));
}

// The keys after the faults: the envelope, departure, worst-run and statistics sections.
std::vector<Key> campaign_tail_keys() {
  const auto departure = field(&Campaign::departure);
  return {
      table::number("envelope_period_s", "s")
          .greater(0)
          .optional("0.1")
          .means("how often alpha, beta and p are kept for envelope.csv")
          .to(field(&Campaign::envelope_period_s)),
      table::section("departure").means("a run departs when it is unbounded or any of its max |errors| exceeds these"),
      table::number("departure.max_abs_alpha_deg", "deg")
          .greater(0)
          .means("max |alpha - alpha_ref|")
          .to_degrees(departure.then(&DepartureLimits::max_abs_alpha_deg)),
      table::number("departure.max_abs_beta_deg", "deg")
          .greater(0)
          .means("max |beta - beta_ref|")
          .to_degrees(departure.then(&DepartureLimits::max_abs_beta_deg)),
      table::number("departure.max_abs_p_deg_s", "deg/s")
          .greater(0)
          .means("max |p - p_ref|")
          .to_degrees(departure.then(&DepartureLimits::max_abs_p_deg_s)),
      table::section("worst").means("per variant, the worst runs by each metric, each with a re-flyable scenario"),
      table::names("worst.metrics", real_metrics(), "a non-empty list of metric names", 1)
          .means("metrics.json's real-valued metrics to rank the runs by")
          .to(field(&Campaign::worst_metrics)),
      table::whole("worst.runs_per_metric", 1, 100)
          .means("how many runs to keep per metric")
          .to(field(&Campaign::worst_runs_per_metric)),
      table::section("statistics")
          .optional()
          .means("how summary.json states the uncertainty of its figures (docs/CAMPAIGNS.md)"),
      table::number("statistics.confidence")
          .bound(Op::kGreater, 0, "")
          .optional("0.95")
          .means("the confidence level, a fraction, of every interval and bound: an interval is two-sided "
                 "((1 - confidence) / 2 in each tail: Clopper-Pearson for a proportion, percentile bootstrap for "
                 "a mean or percentile), a bound one-sided (1 - confidence in its tail; 0 of N runs: upper bound "
                 "1 - (1 - confidence)^(1/N))")
          .to(field(&Campaign::statistics).then(&StatisticsSettings::confidence)),
      table::whole("statistics.bootstrap_resamples", 100, 100000)
          .optional("1000")
          .means("resamples of each bootstrap interval (drawn from streams keyed by the seed and what is "
                 "resampled, so the same for any thread count and sharding)")
          .to(field(&Campaign::statistics).then(&StatisticsSettings::bootstrap_resamples)),
      table::whole("statistics.until_check_every", 1, 1000000000)
          .optional("100")
          .means("fcs-campaign --until checks its target after every this many runs (so the runs it stops at do "
                 "not depend on the thread count)")
          .to(field(&Campaign::statistics).then(&StatisticsSettings::until_check_every)),
  };
}

FileSchema make_campaign_schema() {
  const auto v = field(&Campaign::variants).entry(0);
  FileSchema s{
      FileKind::kCampaign,
      "campaign",
      "config/campaigns/*.yaml",
      "A Monte Carlo campaign (fcs-campaign, docs/CAMPAIGNS.md): a base scenario, the parameters dispersed around "
      "it, the faults drawn per run and the variants every run is flown with. A dispersed parameter is a key of "
      "the base scenario's tree (its own keys, its aircraft and actuator presets' after `aircraft.` and "
      "`actuator.`, a vector or matrix entry by its names), set and written exactly as that key.",
      {
          table::text("name")
              .means("the campaign: it names files, and prefixes the worst runs' scenario names")
              .to(field(&Campaign::name)),
          table::choice(
              "kind", table::named<CampaignKind>({{"control", CampaignKind::kControl}, {"fdir", CampaignKind::kFdir}}))
              .optional("control")
              .means("control: tracking, departures and paired comparisons; fdir: also the FDIR's detections of "
                     "the drawn faults (every variant flies with an fdir preset; runs.csv gains the `fdir.*` "
                     "columns, summary.json the `fdir` tables)")
              .to(field(&Campaign::kind)),
          table::text("description")
              .optional()
              .means("free text (summary.json carries it)")
              .to(field(&Campaign::description)),
          table::preset("base_scenario", "scenarios")
              .means("the scenario every run starts from, `config/scenarios/<name>.yaml`")
              .to(preset_into<Campaign, Scenario>(
                      FileKind::kScenario, field(&Campaign::base),
                      [](const std::string& file, const std::string&) { return config::load_scenario(file); })
                      .named(field(&Campaign::base_scenario_name))
                      .located(field(&Campaign::base_scenario_file))),
          table::number("duration_s", "s")
              .greater(0)
              .optional()
              .means("replaces the base scenario's")
              .to(field(&Campaign::duration_s)),
          table::list("variants", "a non-empty list of {name, controller, allocator, reconfiguration}",
                      "a mapping {name, controller, allocator, reconfiguration}", 1)
              .means("every run is flown with each; paired differences are against the first")
              .to(field(&Campaign::variants)),
          table::text("variants[].name")
              .means("a column prefix in runs.csv and a directory name")
              .to(v.then(&Variant::name)),
          table::preset("variants[].controller", "controllers")
              .optional()
              .means("the controller preset; absent: the base scenario's")
              .to(variant_preset(FileKind::kController, &Variant::controller_config, &Variant::controller,
                                 &Variant::controller_file, &config::load_controller)),
          table::preset("variants[].allocator", "allocators")
              .optional()
              .means("the allocator preset; absent: the base scenario's")
              .to(variant_preset(FileKind::kAllocator, &Variant::allocator_config, &Variant::allocator,
                                 &Variant::allocator_file, &config::load_allocator)),
          table::preset("variants[].fdir", "fdir")
              .optional()
              .means("the fdir preset (docs/FDIR.md); absent: the base scenario's (or none)")
              .to(preset_into<Campaign, FdirConfig>(
                      FileKind::kFdir, v.then(&Variant::fdir_config),
                      [](const std::string& path, const std::string&) { return config::load_fdir(path); })
                      .named(v.then(&Variant::fdir))
                      .located(v.then(&Variant::fdir_file))),
          table::choice("variants[].reconfiguration",
                        table::named_by(&reconfiguration_name,
                                        {Reconfiguration::kNone, Reconfiguration::kTruth, Reconfiguration::kDetected}))
              .optional()
              .means("as the scenario key; absent: the base scenario's")
              .to(v.then(&Variant::reconfiguration)),
          table::map_of("dispersions", "parameter", "a mapping of parameter names to distributions (or {})")
              .optional()
              .means("the parameters drawn per run; a `*` in a row or surface position stands for each, drawn "
                     "independently"),
          table::distribution("dispersions.<parameter>")
              .optional()
              .means("how the parameter is drawn, in the unit of the key it sets; the parameters: " +
                     joined(dispersible_parameters())),
      },
      {{"name, variants[].name", "letters, digits, '-' and '_' (they name files, columns and directories)"},
       {"base_scenario", "no fault of it has an id `campaign-fault-<k>` (the drawn faults' ids)"},
       {"duration_s", "a whole number of the base scenario's steps, at most 1e9 of them"},
       {"variants[].name", "unique"},
       {"variants[].reconfiguration",
        "`detected` needs an `fdir` preset (the variant's or the base scenario's) in "
        "`active` mode"},
       {"variants[].fdir",
        "with `kind: fdir`, every variant has one (its own or the base scenario's); a preset "
        "with `response.allocator`, `park` or `switch_allocator` needs `reconfiguration: detected`"},
       {"statistics.confidence", "less than 1"},
       {"dispersions.<parameter>",
        "a parameter the list names; every number it can draw within the bounds of the key it sets (a `_scale` "
        "> 0); present in the base scenario (a dead zone's keys only with a dead-zone actuator preset, a "
        "reference step's value key only for its channel); no number set by two parameters; a surface's dispersed "
        "position limits keep position_min_deg < position_max_deg and the failsafe position between them"},
       {"dispersions.<parameter>, faults[].*", "a normal distribution's bounds hold at least 1 % of it"},
       {"faults[].*",
        "given when a drawn type needs it, and only when a drawn type reads it; at_s within the run; angle, bias, "
        "growth and amplitude within every candidate surface's limits and travel; factor in [0, 1] (in (0, 1] "
        "with rate_degradation)"},
       {"envelope_period_s",
        "a whole number of steps, no longer than the run (absent: the run's length if "
        "shorter than the default)"},
       {"worst.metrics", "each once"}},
      [](const std::string& path) { load_campaign(path); }};
  for (Key& k : fault_keys()) s.keys.push_back(std::move(k));
  for (Key& k : campaign_tail_keys()) s.keys.push_back(std::move(k));
  return s;
}

}  // namespace

const FileSchema& campaign_schema() {
  static const FileSchema schema = make_campaign_schema();
  return schema;
}

}  // namespace fcs::campaign
