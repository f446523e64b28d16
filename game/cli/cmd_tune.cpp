// `esplab tune SPEC.json`: search a mode's parameters with NLopt (game/tune/tune.h).
#include <iostream>
#include <memory>

#include "common/text_file.h"
#include "game/cli/commands.h"
#include "game/cli/stop_signals.h"
#include "game/tune/metrics.h"
#include "game/tune/tune.h"

namespace game {

void addTuneCommand(CLI::App& app, int& exit_code) {
  auto spec_path = std::make_shared<std::string>();
  auto resume_dir = std::make_shared<std::string>();
  auto s = std::make_shared<tune::TuneSettings>();
  auto quiet = std::make_shared<bool>(false);
  auto no_plots = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "tune", "Search a mode's parameters with NLopt over manoeuvres, drivers and surfaces (spec: data/tune/*.json)");
  cmd->add_option("spec", *spec_path, "tune spec (.json); not with --resume, which reads DIR/spec.json");
  cmd->add_option("--out", s->out_dir, "output folder (default: out/tune-<spec name>)");
  cmd->add_option("--resume", *resume_dir, "continue the interrupted tune in this folder (same result as uninterrupted)");
  cmd->add_option("--jobs,-j", s->jobs, "run threads (default: all cores); the result does not depend on it")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--evaluations", s->max_evaluations, "cap the optimiser's evaluations (smoke runs, benchmarks)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--no-plots", *no_plots, "skip the convergence and sensitivity plots");
  cmd->add_flag("--quiet,-q", *quiet, "no progress output");
  cmd->callback([spec_path, resume_dir, s, quiet, no_plots, &exit_code] {
    tune::TuneSettings settings = *s;
    settings.progress = !*quiet;
    settings.plots = !*no_plots;
    std::string path = *spec_path;
    if (!resume_dir->empty()) {
      if (!path.empty()) throw std::invalid_argument("give a spec or --resume DIR, not both (the folder holds its spec)");
      settings.resume = true;
      settings.out_dir = *resume_dir;
      path = tune::tuneSpecPath(*resume_dir);
    } else if (path.empty()) {
      throw std::invalid_argument("tune needs a spec file (data/tune/*.json) or --resume DIR");
    }
    const std::string text = esplab::readTextFile(path);
    tune::TuneSpec spec = tune::parseTuneSpec(text, path, tune::registryCatalogue());
    if (settings.resume) tune::restoreSpecIdentity(spec, settings.out_dir);
    StopSignals signals;
    const tune::TuneSummary summary = tune::runTune(spec, text, settings, std::cerr, &g_stop);
    if (summary.interrupted) {
      std::cerr << "esplab tune: interrupted after " << summary.evaluations << " evaluations; continue with "
                << "esplab tune --resume " << summary.out_dir << "\n";
      exit_code = 130;
      return;
    }
    std::cout << "tuned " << spec.parameters.size() << " parameters of " << spec.base.name << " in "
              << summary.evaluations << " evaluations (" << summary.replayed << " from the journal): objective "
              << summary.baseline.objective << " -> " << summary.best.objective
              << (summary.feasible ? "" : " (no candidate met every constraint)") << "\n";
    for (std::size_t i = 0; i < spec.parameters.size() && i < summary.best.values.size(); ++i)
      std::cout << "  " << spec.parameters[i].key << " = " << summary.best.values[i] << "\n";
    std::cout << "mode file: " << summary.mode_file << "\nreport: " << summary.out_dir << "/report.html\n";
    exit_code = summary.feasible ? 0 : 1;
  });
}

}  // namespace game
