// asmv trace synth: teaching traces from keyframes.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "tools/base/error.h"
#include "sim/trace.h"
#include "sim/trace_synth.h"
#include "tools/asmv/commands.h"
#include "tools/base/atomic_file.h"

namespace asmv::cli {
namespace {

struct SynthArguments {
  std::string keyframes;
  std::string output;
  std::optional<std::uint64_t> seed;
  std::optional<double> rate_hz;
  double max_samples = sim::SynthOptions().max_samples;
};

void RunSynth(const SynthArguments& args) {
  const sim::KeyframeFile keyframes = sim::LoadKeyframes(args.keyframes);
  sim::SynthOptions options;
  options.seed = args.seed;
  options.rate_hz = args.rate_hz;
  options.max_samples = args.max_samples;
  // All or nothing: a failed run leaves the earlier trace and its CSVs as they were.
  WriteFilesAtomically(sim::SynthesizedTraceFiles(keyframes, options, args.output));
}

}  // namespace

void AddTraceCommands(CLI::App& app) {
  CLI::App* trace = app.add_subcommand("trace", "Teaching traces");
  trace->require_subcommand(1);
  auto args = std::make_shared<SynthArguments>();
  CLI::App* synth = trace->add_subcommand(
      "synth",
      "Make a teaching trace from keyframes: smooth motions sampled at the tracker rate, with\n"
      "seeded hand noise (tremor, a release a little off the goal). Writes the trace YAML and\n"
      "one CSV per task beside it (<output stem>_<part>.csv).");
  synth->add_option("KEYFRAMES", args->keyframes, "Keyframe file (YAML)")->required();
  synth->add_option("-o,--output", args->output, "Trace file to write (YAML)")->required();
  synth->add_option("--seed", args->seed, "Noise seed (default: the keyframe file's)")
      ->check(NonNegative());
  synth->add_option("--rate", args->rate_hz, "Sample rate in Hz (default: the keyframe file's)")
      ->check(Positive());
  synth->add_option("--max-samples", args->max_samples, "Most samples the trace may have")
      ->capture_default_str()
      ->check(Positive());
  synth->callback([args] { RunSynth(*args); });
}

}  // namespace asmv::cli
