// cairn synth: the physics-verified synthetic benchmark. Per scene: random table-top objects
// settled in Bullet, support ground truth by removal, a Kinect-like organized cloud from a random
// viewpoint (binary_compressed PCD, mosd labels) and the true primitives.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <regex>
#include <sstream>

#include "cairn/core/error.h"
#include "cairn/core/json.h"
#include "cairn/eval/support_ground_truth.h"
#include "cairn/perception/pcd_io.h"
#include "cairn/synthetic/camera.h"
#include "cairn/synthetic/renderer.h"
#include "cairn/synthetic/scene_generator.h"
#include "command.h"
#include "common.h"
#include "option_checks.h"

namespace cairn::cli {
namespace {

/// Objects with fewer points than this make a scene's ground truth "uncertain" (with a note).
constexpr int kFewPoints = 50;

struct SynthArgs {
  int scenes = 0;
  std::uint64_t seed = 1;
  std::string out;
  std::string objects = "2..8";
  std::string prefix = "synth";
  std::string summary = "-";
  std::string weights;  // "single=W,stacked=W,..." (empty: the generator's defaults)
  bool noise = true;
};

/// Sets the structure weights named in "single=W,stacked=W,bridge=W,leaning=W,top-down=W"
/// (unnamed ones keep their values). @throws InputError for an unknown name or a bad number.
void parseWeights(const std::string& text, synthetic::SceneGeneratorOptions* options) {
  const std::map<std::string, double*> fields = {{"single", &options->weight_single},
                                                 {"stacked", &options->weight_stacked},
                                                 {"bridge", &options->weight_bridge},
                                                 {"leaning", &options->weight_leaning},
                                                 {"top-down", &options->weight_top_down}};
  static const std::regex kItem(R"(\s*([a-z-]+)\s*=\s*([0-9]*\.?[0-9]+)\s*)");
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::smatch m;
    throwInputErrorUnless(std::regex_match(item, m, kItem),
                          "--weights: \"" + item + "\" is not NAME=W (W a number >= 0)");
    const auto it = fields.find(m[1].str());
    throwInputErrorUnless(it != fields.end(),
                          "--weights: unknown structure \"" + m[1].str() +
                              "\" (single, stacked, bridge, leaning, top-down)");
    *it->second = std::stod(m[2].str());
  }
}

/// "MIN..MAX" or "N". @throws InputError.
std::pair<int, int> parseRange(const std::string& text) {
  static const std::regex kRange(R"(\s*(\d{1,3})\s*(?:\.\.\s*(\d{1,3})\s*)?)");
  std::smatch m;
  throwInputErrorUnless(std::regex_match(text, m, kRange),
                        "--objects: \"" + text + "\" is not MIN..MAX (e.g. 2..8) or N");
  const int lo = std::stoi(m[1].str());
  const int hi = m[2].matched ? std::stoi(m[2].str()) : lo;
  throwInputErrorUnless(lo >= 1, "--objects: MIN must be at least 1");
  throwInputErrorUnless(lo <= hi, "--objects: MIN (" + std::to_string(lo) +
                                      ") is greater than MAX (" + std::to_string(hi) + ")");
  throwInputErrorUnless(hi <= 64, "--objects: MAX must be at most 64");
  return {lo, hi};
}

/// Creates `dir` if needed and checks that files can be written in it. @throws InputError.
void prepareDirectory(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  throwInputErrorUnless(fs::is_directory(dir, ec),
                        dir + ": cannot create the output directory" +
                            (ec ? " (" + ec.message() + ")" : std::string()));
  const fs::path probe = fs::path(dir) / ".cairn-synth-probe";
  {
    std::ofstream out(probe);
    throwInputErrorUnless(static_cast<bool>(out << "probe"),
                          dir + ": the output directory is not writable");
  }
  fs::remove(probe, ec);
}

std::string sceneName(const std::string& prefix, int index, int total) {
  const int width = std::max(3, static_cast<int>(std::to_string(total - 1).size()));
  std::string number = std::to_string(index);
  return prefix + std::string(static_cast<std::size_t>(width) - number.size(), '0') + number;
}

nlohmann::json poseJson(const Eigen::Isometry3d& X) { return toJson(Eigen::MatrixXd(X.matrix())); }

int runSynth(const SynthArgs& args) {
  throwInputErrorUnless(args.scenes >= 1,
                        "--scenes: must be at least 1 (got " + std::to_string(args.scenes) + ")");
  const auto [min_objects, max_objects] = parseRange(args.objects);
  throwInputErrorUnless(!args.out.empty(), "--out: empty directory name");
  throwInputErrorUnless(std::regex_match(args.prefix, std::regex("[A-Za-z][A-Za-z0-9_-]*")),
                        "--prefix: \"" + args.prefix + "\" is not a simple name");
  synthetic::SceneGeneratorOptions options;
  options.min_objects = min_objects;
  options.max_objects = max_objects;
  if (!args.weights.empty()) parseWeights(args.weights, &options);
  std::string why;
  if (!options.isValid(&why)) throw InputError("generator options: " + why);
  prepareDirectory(args.out);
  synthetic::RenderOptions render;
  render.noise = args.noise;
  render.quantize = args.noise;
  const synthetic::CameraIntrinsics intrinsics;

  eval::SupportGroundTruth direct;
  eval::SupportGroundTruth transitive;
  nlohmann::json per_scene = nlohmann::json::array();
  std::map<std::string, std::string> notes;
  int total_objects = 0, total_direct = 0, total_attempts = 0, invisible = 0;
  const auto start = std::chrono::steady_clock::now();
  Progress progress("cairn synth", args.scenes);
  for (int i = 0; i < args.scenes; ++i) {
    const std::string name = sceneName(args.prefix, i, args.scenes);
    // Independent streams per scene: scene i does not depend on how many scenes are made.
    Rng generator_rng(splitSeed(args.seed, 2 * static_cast<std::uint64_t>(i)));
    Rng render_rng(splitSeed(args.seed, 2 * static_cast<std::uint64_t>(i) + 1));
    const synthetic::GeneratedScene generated = synthetic::generateScene(options, generator_rng);
    const PointCloud cloud =
        synthetic::renderScene(generated.scene_W, generated.X_WC, intrinsics, render, render_rng);
    const std::filesystem::path dir(args.out);
    perception::writePcd((dir / (name + ".pcd")).string(), cloud,
                         perception::PcdEncoding::kBinaryCompressed);

    // Visible points per object.
    std::map<int, int> points;
    for (const SceneObject& object : generated.scene_W.objects) points[object.id] = 0;
    for (std::uint32_t label : cloud.labels) {
      if (label >= 20) ++points[static_cast<int>(label / 10)];
    }
    nlohmann::json visible = nlohmann::json::object();
    for (const auto& [id, count] : points) {
      visible[std::to_string(id)] = count;
      if (count == 0) ++invisible;
    }

    // Caveats, as mOSD's "uncertain" entries: objects the camera hardly sees, and objects that no
    // single removal moves (redundant support: the definition gives them no supporter).
    std::string note;
    for (const auto& [id, count] : points) {
      if (count < kFewPoints) {
        note += "object " + std::to_string(id) + " has " + std::to_string(count) + " points; ";
      }
    }
    for (int id : generated.truth.objects) {
      bool supported = false;
      for (const auto& edge : generated.truth.direct) supported = supported || edge.second == id;
      if (!supported) {
        note += "object " + std::to_string(id) + " has no single supporter (redundant support); ";
      }
    }
    if (!note.empty()) note.resize(note.size() - 2);

    eval::SceneSupportTruth d;
    d.name = name;
    d.category = generated.category;
    d.objects = generated.truth.objects;
    d.support = generated.truth.direct;
    d.confidence = note.empty() ? "certain" : "uncertain";
    eval::SceneSupportTruth t = d;
    t.support = generated.truth.transitive;
    direct.scenes.emplace(name, d);
    transitive.scenes.emplace(name, t);
    notes[name] = note;

    const Scene scene_C = synthetic::toCameraFrame(generated.scene_W, generated.X_WC);
    nlohmann::json truth_json = {
        {"format", "cairn-synthetic-scene/1"},
        {"name", name},
        {"frames",
         "scene: camera frame C of the cloud (x right, y down, z forward, m); "
         "scene_world: world W (table z = 0, +z up); X_WC maps C to W"},
        {"scene", toJson(scene_C)},
        {"scene_world", toJson(generated.scene_W)},
        {"X_WC", poseJson(generated.X_WC)},
        {"intrinsics",
         {{"fx", intrinsics.fx},
          {"fy", intrinsics.fy},
          {"cx", intrinsics.cx},
          {"cy", intrinsics.cy},
          {"width", intrinsics.width},
          {"height", intrinsics.height}}},
        {"structures", generated.structures},
        {"visible_points", visible},
        {"lost_state", generated.truth.lost_state},
        {"touching", generated.truth.touching},
    };
    writeJsonFile((dir / (name + ".json")).string(), truth_json);

    total_objects += static_cast<int>(generated.scene_W.objects.size());
    total_direct += static_cast<int>(generated.truth.direct.size());
    total_attempts += generated.attempts;
    per_scene.push_back({{"name", name},
                         {"objects", generated.scene_W.objects.size()},
                         {"direct_edges", generated.truth.direct.size()},
                         {"category", generated.category},
                         {"attempts", generated.attempts}});
    progress.step(name);
  }
  progress.done();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const std::string edge_direct =
      "[A, B] = A directly supports B: they touch, and removing A makes B lose its motionless "
      "state (moves > 1 cm or turns > 5 deg in 1 s of Bullet simulation); A may be \"table\"";
  const std::string label_scheme =
      "mosd: label 0 = no data, 1 = the supporting table, >= 20: object id = label // 10";
  nlohmann::json direct_json = toJson(direct);
  direct_json["label_scheme"] = label_scheme;
  direct_json["edge"] = edge_direct;
  direct_json["generator"] = {{"command", "cairn synth"},
                              {"seed", args.seed},
                              {"scenes", args.scenes},
                              {"objects", {min_objects, max_objects}},
                              {"weights",
                               {{"single", options.weight_single},
                                {"stacked", options.weight_stacked},
                                {"bridge", options.weight_bridge},
                                {"leaning", options.weight_leaning},
                                {"top-down", options.weight_top_down}}},
                              {"noise", args.noise}};
  nlohmann::json transitive_json = toJson(transitive);
  for (const auto& [name, note] : notes) {
    direct_json["scenes"][name]["note"] = note;
    transitive_json["scenes"][name]["note"] = note;
  }
  transitive_json["label_scheme"] = label_scheme;
  transitive_json["edge"] =
      "[A, B] = A supports B directly or through a chain of direct supports (the transitive "
      "closure of support.json)";
  transitive_json["generator"] = direct_json["generator"];
  const std::filesystem::path dir(args.out);
  writeJsonFile((dir / "support.json").string(), direct_json);
  writeJsonFile((dir / "support_transitive.json").string(), transitive_json);

  nlohmann::json summary = {
      {"command", "synth"},
      {"out", args.out},
      {"scenes", args.scenes},
      {"seed", args.seed},
      {"objects", {min_objects, max_objects}},
      {"total_objects", total_objects},
      {"objects_without_points", invisible},
      {"direct_edges", total_direct},
      {"attempts", total_attempts},
      {"seconds", seconds},
      {"scenes_per_minute", seconds > 0.0 ? 60.0 * args.scenes / seconds : 0.0},
      {"files", {"support.json", "support_transitive.json", "NAME.pcd", "NAME.json"}},
      {"per_scene", per_scene},
  };
  writeJsonFile(args.summary, summary);
  return 0;
}

}  // namespace

void addSynthCommand(CLI::App& app, Runner& runner) {
  auto args = std::make_shared<SynthArgs>();
  CLI::App* cmd = app.add_subcommand(
      "synth",
      "Generate a physics-verified synthetic benchmark: random table-top scenes settled in "
      "Bullet, support ground truth by removing each object, Kinect-like clouds.\n"
      "Writes DIR/NAME.pcd (640x480 organized, binary_compressed, mosd labels), DIR/NAME.json "
      "(true primitives, camera frame and world), DIR/support.json (direct support, the format "
      "of mOSD's support.json) and DIR/support_transitive.json. The same seed gives the same "
      "files. Prints a JSON summary.");
  cmd->add_option("--scenes", args->scenes, "number of scenes (>= 1)")->required();
  cmd->add_option("--seed", args->seed, "random seed")
      ->check(unsignedInteger())
      ->capture_default_str();
  cmd->add_option("--out", args->out, "output directory (created if missing)")->required();
  cmd->add_option("--objects", args->objects, "objects per scene: MIN..MAX or N")
      ->capture_default_str();
  cmd->add_option("--prefix", args->prefix, "scene name prefix (NAME = PREFIX + index)")
      ->capture_default_str();
  cmd->add_option("--summary", args->summary, "where to write the JSON summary (- = stdout)")
      ->capture_default_str();
  cmd->add_option("--weights", args->weights,
                  "relative frequencies of the structures, e.g. "
                  "single=0.1,stacked=0.3,bridge=0.2,leaning=0.2,top-down=0.2 (unnamed: default "
                  "0.40/0.25/0.12/0.12/0.11)");
  cmd->add_flag("!--no-noise", args->noise, "render exact depth (no noise, no quantization)");
  cmd->callback([args, &runner] { runner = [args] { return runSynth(*args); }; });
}

}  // namespace cairn::cli
