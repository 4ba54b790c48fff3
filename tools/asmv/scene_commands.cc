// asmv scene init|check: author a scene from mesh files, and check a scene before use.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <set>

#include "parts/convex_decomposition.h"
#include "parts/convex_hull.h"
#include "parts/mass_properties.h"
#include "parts/mesh_check.h"
#include "parts/mesh_import.h"
#include "parts/mesh_repair.h"
#include "parts/shapes.h"
#include "sim/assembly_mates.h"
#include "sim/replay.h"
#include "sim/scene.h"
#include "sim/scene_writer.h"
#include "sim/trace.h"
#include "tools/asmv/cache_dir.h"
#include "tools/asmv/commands.h"
#include "tools/base/atomic_file.h"
#include "tools/base/constants.h"
#include "tools/base/error.h"
#include "tools/base/number_format.h"

namespace asmv::cli {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;

// `--repair` and its settings, shared by init and check.
struct RepairArguments {
  std::string steps;
  double weld_tolerance_mm = 0.001;
  int max_hole_edges = parts::MeshRepairOptions{}.max_hole_edges;
};

constexpr const char* kAllRepairSteps = "weld,degenerate,non-manifold,orient,t-junctions,holes";

// The repair `args` asks for, or nullopt for `none`. Throws asmv::Error for an unknown step.
std::optional<parts::MeshRepairOptions> RepairOptions(const RepairArguments& args) {
  if (args.steps == "none") return std::nullopt;
  parts::MeshRepairOptions options;
  options.weld = options.drop_degenerate = options.split_non_manifold = options.orient =
      options.split_t_junctions = options.fill_holes = false;
  std::string rest = args.steps + ",";
  for (size_t comma; (comma = rest.find(',')) != std::string::npos; rest.erase(0, comma + 1)) {
    const std::string step = rest.substr(0, comma);
    if (step == "weld") options.weld = true;
    else if (step == "degenerate") options.drop_degenerate = true;
    else if (step == "non-manifold") options.split_non_manifold = true;
    else if (step == "orient") options.orient = true;
    else if (step == "t-junctions") options.split_t_junctions = true;
    else if (step == "holes") options.fill_holes = true;
    else throw Error("--repair: unknown step '" + step + "' (expected none or some of " + kAllRepairSteps + ")");
  }
  options.weld_tolerance_m = args.weld_tolerance_mm / kMmPerM;
  options.max_hole_edges = args.max_hole_edges;
  return options;
}

void AddRepairOptions(CLI::App* command, RepairArguments& args, const std::string& default_steps) {
  args.steps = default_steps;
  command->add_option("--repair", args.steps,
                      std::string("Mesh repair steps, comma-separated: ") + kAllRepairSteps + ", or none")
      ->capture_default_str();
  command->add_option("--weld-tolerance", args.weld_tolerance_mm, "Repair: weld vertices closer than this, mm")
      ->capture_default_str()
      ->check(NonNegative());
  command->add_option("--max-hole-edges", args.max_hole_edges, "Repair: fill holes of at most this many edges")
      ->capture_default_str()
      ->check(CLI::Range(3, 1 << 30));
}

// A robot cell's largest part holds at least 1 cm^3 (8 g of steel) and at most 1 m^3 (more
// than any robot of a cell lifts, in any metal).
constexpr double kSmallestPlausibleVolume_m3 = 1e-6;
constexpr double kLargestPlausibleVolume_m3 = 1.0;

struct UnitChoice {
  sim::LengthUnit unit;
  std::string reason;
};

// The unit of unit-less mesh files whose largest part's convex hull holds `volume` cubic
// units (the files' numbers), and why: the first of mm (what CAD systems export), m (robot
// and simulation assets), cm in which that volume is plausible for a robot cell's part; when
// none is, the one nearest to plausible (by ratio). The volume changes a thousandfold from mm
// to cm and a millionfold from cm to m while the plausible range spans a millionfold, so at
// most two readings are plausible (mm and cm, or m and cm at the range's edge); a 20 mm cube
// is then read in mm, not as a 20 cm one, and ASAP's parts (11 to 34 cubic units) in cm.
UnitChoice InferUnit(double volume) {
  if (!(volume > 0)) {
    return {sim::LengthUnit::kMillimetre,
            "the parts' vertices span no volume (every mesh is flat), so their size says "
            "nothing: mm, what CAD systems export"};
  }
  const sim::LengthUnit order[] = {sim::LengthUnit::kMillimetre, sim::LengthUnit::kMetre,
                                   sim::LengthUnit::kCentimetre};
  sim::LengthUnit unit = order[0];
  double best = std::numeric_limits<double>::infinity();
  std::string readings;
  for (const sim::LengthUnit u : order) {
    const double volume_m3 = volume * std::pow(sim::MetresPer(u), 3);
    // How far outside the plausible range, as a ratio (1 inside it).
    const double off = std::max(
        {1.0, kSmallestPlausibleVolume_m3 / volume_m3, volume_m3 / kLargestPlausibleVolume_m3});
    if (off < best) best = off, unit = u;
    readings += (readings.empty() ? "" : ", ") + Significant(volume_m3 * 1e6, 4) + " cm^3 in " +
                sim::LengthUnitName(u);
  }
  std::string reason = "the largest part's convex hull holds " + Significant(volume, 4) +
                       " cubic units: " + readings +
                       "; a robot cell's largest part holds 1 cm^3 to 1 m^3";
  if (best > 1.0) {
    reason += ", which no unit gives: the nearest";
  } else {
    reason += ", which " + std::string(sim::LengthUnitName(unit)) + " gives first of mm, m, cm";
  }
  return {unit, reason};
}

// The volume of the convex hull of `mesh`'s vertices, in cubic units of its numbers (0 when
// they span no volume).
double HullVolume(const parts::TriangleMesh& mesh) {
  return parts::ConvexHullVolume(parts::ComputeConvexHull(mesh.vertices));
}

struct InitOptions {
  std::vector<std::string> inputs;
  std::string output;
  std::string units = "auto";
  RepairArguments repair;
  bool assembled = false;
  std::string poses;          // assembled poses file, with --assembled
  double contact_gap = -1;    // in --units; negative: the inference's default
  double fit_clearance = -1;  // in --units; negative: the inference's default
  double density_kg_m3 = sim::kDefaultDensity_kg_m3;
};

// Parts on the table keep this gap between their footprints, and this margin to its edge.
constexpr double kLayoutGap_m = 0.03;
constexpr double kTableMargin_m = 0.05;
// Tables are at least this wide; rows of parts wrap at this width.
constexpr double kMinTableWidth_m = 1.0;
constexpr double kTableThickness_m = 0.05;

bool IsMeshFile(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".stl" || ext == ".obj" || ext == ".ply" || ext == ".dae" || ext == ".gltf" ||
         ext == ".glb";
}

bool HasOwnUnit(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".dae" || ext == ".gltf" || ext == ".glb";
}

// A part id from a file name: letters, digits, '_' and '-' kept, anything else '_'.
std::string IdFromFile(const fs::path& path) {
  std::string id = path.stem().string();
  for (char& c : id) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') c = '_';
  }
  return id;
}

std::vector<fs::path> MeshFiles(const std::vector<std::string>& inputs) {
  std::vector<fs::path> files;
  if (inputs.size() == 1 && fs::is_directory(inputs[0])) {
    for (const auto& entry : fs::directory_iterator(inputs[0])) {
      if (entry.is_regular_file() && IsMeshFile(entry.path())) files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    if (files.empty()) throw Error(inputs[0] + ": no mesh files (stl, obj, ply, dae, gltf, glb)");
    return files;
  }
  for (const std::string& input : inputs) {
    if (fs::is_directory(input)) throw Error(input + ": give one folder, or mesh files");
    if (!fs::is_regular_file(input)) throw Error(input + ": mesh file not found");
    files.push_back(input);
  }
  return files;
}

// A pose without rotation.
Eigen::Isometry3d Translation(const Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = p;
  return X;
}

struct AuthoredPart {
  std::string id;
  std::string mesh_path;  // absolute
  parts::MeshReport report;
  parts::MassProperties mass;
  parts::TriangleMesh mesh_P;
  Eigen::Isometry3d X_AP = Eigen::Isometry3d::Identity();  // in the assembly frame A
  Vector3d start_m = Vector3d::Zero();  // X_WP translation at the start
};

void RunInit(const InitOptions& options) {
  std::optional<sim::LengthUnit> unit = sim::ParseLengthUnit(options.units);
  if (!unit && options.units != "auto") {
    throw Error("--units: unknown unit '" + options.units + "' (expected auto, m, cm or mm)");
  }
  const std::optional<parts::MeshRepairOptions> repair = RepairOptions(options.repair);
  if (!(options.density_kg_m3 > 0) || !std::isfinite(options.density_kg_m3)) {
    throw Error("--density: expected a positive density in kg/m^3");
  }
  const fs::path output_dir = fs::absolute(options.output).parent_path();
  if (!options.poses.empty() && !options.assembled) throw Error("--poses: needs --assembled");

  // Read every mesh in its file's numbers (COLLADA and glTF in metres).
  struct Read {
    fs::path file;
    parts::ImportedMesh mesh;
  };
  std::vector<Read> read;
  double largest_unitless = -1;  // hull volume, cubic units; negative: no unit-less file
  for (const fs::path& file : MeshFiles(options.inputs)) {
    read.push_back({file, parts::ImportMesh(file.string())});
    if (!HasOwnUnit(file)) {
      largest_unitless = std::max(largest_unitless, HullVolume(read.back().mesh.mesh));
    }
  }
  if (!unit && largest_unitless < 0) {
    unit = sim::LengthUnit::kMetre;  // the unit the scene's COLLADA and glTF meshes are read in
    std::cout << "units: m (every mesh carries its own unit; give --units to choose)\n";
  }
  if (!unit) {
    const UnitChoice choice = InferUnit(largest_unitless);
    unit = choice.unit;
    std::cout << "units: " << sim::LengthUnitName(*unit) << " (inferred: " << choice.reason
              << "; give --units to choose)\n";
  }
  const double metres_per_unit = sim::MetresPer(*unit);
  std::map<std::string, Eigen::Isometry3d> poses;
  if (!options.poses.empty()) poses = sim::LoadAssembledPoses(options.poses, metres_per_unit);
  std::set<std::string> poses_used;

  std::vector<AuthoredPart> authored;
  std::vector<std::pair<std::string, std::string>> repaired_files;  // path, bytes
  std::set<std::string> ids;
  Vector3d assembly_lo = Vector3d::Constant(1e300), assembly_hi = Vector3d::Constant(-1e300);
  for (Read& entry : read) {
    const fs::path& file = entry.file;
    parts::ImportedMesh& mesh = entry.mesh;
    AuthoredPart part;
    part.id = IdFromFile(file);
    if (!ids.insert(part.id).second) {
      throw Error(file.string() + ": duplicate part id '" + part.id + "' (two files with that name)");
    }
    if (!HasOwnUnit(file)) {
      for (Vector3d& v : mesh.mesh.vertices) v *= metres_per_unit;
    }
    for (const std::string& warning : mesh.warnings) std::cerr << "asmv: warning: " << warning << '\n';
    part.mesh_path = fs::absolute(file).string();
    std::vector<std::string> refused;
    if (repair) {
      parts::MeshRepair repaired = parts::RepairMesh(mesh.mesh, *repair);
      for (const std::string& line : parts::DescribeRepair(repaired.report, *repair, file.string())) {
        std::cout << "repair: " << line << '\n';
      }
      if (!repaired.report.refused_holes.empty()) {
        refused = parts::DescribeRepair(parts::MeshRepairReport{.refused_holes = repaired.report.refused_holes},
                                        *repair, file.string());
      }
      if (repaired.report.changed()) {
        // The repaired mesh goes beside the scene, in the scene's unit, and the part uses it.
        mesh.mesh = std::move(repaired.mesh);
        part.mesh_path = (output_dir / "repaired" / (part.id + ".stl")).string();
        parts::TriangleMesh in_units = mesh.mesh;
        for (Vector3d& v : in_units.vertices) v /= metres_per_unit;
        repaired_files.emplace_back(part.mesh_path, parts::BinaryStlBytes(in_units));
      }
    }
    part.report = parts::CheckMesh(mesh.mesh);
    if (!part.report.usable_for_dynamics()) {
      std::string message = file.string() + ": cannot be used as a part:";
      for (const std::string& problem : part.report.problems) message += " " + problem + ";";
      message.pop_back();
      for (const std::string& line : refused) message += "; " + line.substr(file.string().size() + 2);
      throw Error(message);
    }
    part.mass = parts::ComputeMassProperties(mesh.mesh, options.density_kg_m3);
    part.mesh_P = mesh.mesh;
    if (!options.poses.empty()) {
      // By part id, by file name, or by file name without its extension.
      for (const std::string& key : {part.id, file.filename().string(), file.stem().string()}) {
        if (auto it = poses.find(key); it != poses.end()) {
          part.X_AP = it->second;
          poses_used.insert(key);
          break;
        }
        if (key == file.stem().string()) {
          throw Error(options.poses + ": no pose for part '" + part.id + "' (" + file.string() + ")");
        }
      }
    }
    for (const Vector3d& v : mesh.mesh.vertices) {
      assembly_lo = assembly_lo.cwiseMin(part.X_AP * v);
      assembly_hi = assembly_hi.cwiseMax(part.X_AP * v);
    }
    authored.push_back(std::move(part));
  }

  // Shelf layout in rows along x, from the table's front left corner. With --assembled the
  // assembly (all meshes in their common frame) takes the first place; every part follows.
  struct Footprint {
    Vector3d lo, hi;
  };
  std::vector<Footprint> footprints;
  if (options.assembled) footprints.push_back({assembly_lo, assembly_hi});
  for (const AuthoredPart& part : authored) footprints.push_back({part.report.min_corner_m, part.report.max_corner_m});
  double widest = 0;
  for (const Footprint& f : footprints) widest = std::max(widest, f.hi.x() - f.lo.x());
  const double row_width = std::max(kMinTableWidth_m - 2 * kTableMargin_m, widest);
  std::vector<Vector3d> spots;  // where each footprint's min corner goes (x, y), z = -lo.z
  double x = 0, y = 0, row_depth = 0;
  for (const Footprint& f : footprints) {
    const Vector3d size = f.hi - f.lo;
    if (x > 0 && x + size.x() > row_width) {
      x = 0;
      y += row_depth + kLayoutGap_m;
      row_depth = 0;
    }
    spots.push_back(Vector3d(x, y, 0));
    x += size.x() + kLayoutGap_m;
    row_depth = std::max(row_depth, size.y());
  }
  const Vector3d table_size(row_width + 2 * kTableMargin_m, y + row_depth + 2 * kTableMargin_m,
                            kTableThickness_m);
  // World: table top at z = 0, centred on the origin.
  const Vector3d front_left(-table_size.x() / 2 + kTableMargin_m, -table_size.y() / 2 + kTableMargin_m, 0);
  auto placement = [&](size_t k) {  // translation putting footprint k on its spot
    const Footprint& f = footprints[k];
    return Vector3d(front_left.x() + spots[k].x() - f.lo.x(), front_left.y() + spots[k].y() - f.lo.y(), -f.lo.z());
  };
  const size_t first_part = options.assembled ? 1 : 0;
  for (size_t i = 0; i < authored.size(); ++i) authored[i].start_m = placement(first_part + i);

  sim::Scene scene;
  scene.directory = output_dir.string();
  scene.units = *unit;
  scene.workstation.table_size_m = table_size;
  scene.workstation.X_WT = Translation(Vector3d(0, 0, -table_size.z() / 2));
  sim::SceneWriteOptions write;
  write.header_comments = {
      "Scene authored by `asmv scene init` from " + std::to_string(authored.size()) +
          " mesh files.",
      options.assembled ? "Part frames are the mesh files' frames. `asmv teach auto` adds a robot and keyframes."
                        : "Part frames are the mesh files' frames. Add mate frames, a robot and a trace as needed."};
  for (const AuthoredPart& part : authored) {
    sim::ScenePart& scene_part = scene.parts.emplace_back();
    scene_part.id = part.id;
    scene_part.mesh_path = part.mesh_path;
    scene_part.density_kg_m3 = options.density_kg_m3;
    scene_part.X_WP_start = Translation(part.start_m);
    scene_part.mesh_P = part.mesh_P;
    if (options.assembled) scene_part.X_WP_assembled = Translation(placement(0)) * part.X_AP;
    write.part_comments.push_back(std::to_string(part.report.triangle_count) +
                                  " triangles, volume " + Significant(part.mass.volume_m3, 6) +
                                  " m^3, mass " + Significant(part.mass.mass_kg, 6) + " kg");
  }
  for (const auto& [key, X] : poses) {
    if (!poses_used.count(key)) std::cerr << "asmv: warning: " << options.poses << ": '" << key << "' names no part\n";
  }
  if (options.assembled) {
    parts::MateInferenceOptions inference;
    if (options.contact_gap >= 0) inference.contact_gap_m = options.contact_gap * metres_per_unit;
    if (options.fit_clearance >= 0) {
      inference.max_fit_clearance_m = options.fit_clearance * metres_per_unit;
    }
    const std::vector<sim::SceneMate> mates = sim::AddInferredMates(scene, inference);
    write.header_comments.push_back("Mates inferred from the assembled poses (carrier -> placed):");
    for (const sim::SceneMate& mate : mates) {
      const std::string line = sim::DescribeMate(mate, *unit);
      std::cerr << "mate " << line << "\n";
      write.header_comments.push_back("  " + line);
    }
    if (mates.empty()) write.header_comments.push_back("  none");
    std::cerr << mates.size() << " mates inferred\n";
  }
  if (options.assembled && options.poses.empty()) {
    // Meshes that share an origin and a size were probably not exported in assembly
    // coordinates (each in its own frame): their assembled poses would overlap.
    for (size_t i = 0; i < authored.size(); ++i) {
      for (size_t j = i + 1; j < authored.size(); ++j) {
        const auto& a = authored[i].report;
        const auto& b = authored[j].report;
        const double tolerance = 0.01 * std::max(a.largest_size_m, b.largest_size_m);
        if ((a.min_corner_m - b.min_corner_m).norm() < tolerance && (a.max_corner_m - b.max_corner_m).norm() < tolerance) {
          std::cerr << "asmv: warning: " << authored[i].id << " and " << authored[j].id
                    << " occupy the same box in their files: were the meshes exported in "
                       "assembly coordinates (--assembled)?\n";
        }
      }
    }
  }
  if (!repaired_files.empty()) fs::create_directories(output_dir / "repaired");
  repaired_files.emplace_back(options.output, sim::FormatSceneYaml(scene, write));
  WriteFilesAtomically(repaired_files);
  std::cout << "wrote " << options.output << ": " << authored.size() << " parts, table "
            << Significant(table_size.x(), 6) << " x " << Significant(table_size.y(), 6) << " m\n";
}

struct CheckOptions {
  std::string scene;
  bool decompose = true;
  int jobs = 1;
  RepairArguments repair;
};

// A part this large or small (metres) is probably in another unit than the scene's.
constexpr double kLargestPlausiblePart_m = 20.0;
constexpr double kSmallestPlausiblePart_m = 0.1e-3;

std::string Cell(const std::string& text, size_t width) {
  return text.size() >= width ? text + " " : text + std::string(width - text.size(), ' ');
}

void CheckScene(const CheckOptions& options) {
  sim::SceneLoadOptions load;
  load.repair = RepairOptions(options.repair);
  const sim::Scene scene = sim::LoadScene(options.scene, load);
  std::cout << "scene " << scene.path << ": " << scene.parts.size() << " parts, units "
            << sim::LengthUnitName(scene.units) << "\n";
  std::cout << Cell("part", 18) << Cell("triangles", 10) << Cell("volume_cm3", 12) << Cell("mass_kg", 10)
            << Cell("collision", 11) << Cell("pieces", 7) << Cell("frames", 7) << "warnings\n";
  int warning_count = 0;
  std::vector<parts::Decomposition> decomposed(scene.parts.size());
  if (options.decompose) {
    parts::DecompositionOptions decomposition;
    decomposition.cache_dir = CacheDirectory();
    decomposed = sim::DecomposeParts(scene, decomposition, options.jobs);
  }
  for (size_t i = 0; i < scene.parts.size(); ++i) {
    const sim::ScenePart& part = scene.parts[i];
    if (load.repair) {
      for (const std::string& line : parts::DescribeRepair(part.repair, *load.repair, part.mesh_path)) {
        std::cout << "repair: " << line << "\n";
      }
    }
    std::vector<std::string> warnings = part.import_warnings;
    warnings.insert(warnings.end(), part.mesh_report.warnings.begin(), part.mesh_report.warnings.end());
    const double size_m = part.mesh_report.largest_size_m;
    if (size_m > kLargestPlausiblePart_m || size_m < kSmallestPlausiblePart_m) {
      const double numbers = size_m / sim::MetresPer(scene.units);
      const UnitChoice likely =
          InferUnit(HullVolume(part.mesh_P) / std::pow(sim::MetresPer(scene.units), 3));
      std::string warning = "the part is " + Significant(size_m, 4) + " m across, " +
                            (size_m > kLargestPlausiblePart_m ? "more than 20 m" : "less than 0.1 mm");
      if (likely.unit != scene.units) {
        warning += ": its mesh is probably in " + std::string(sim::LengthUnitName(likely.unit)) + " (" +
                   Significant(numbers * sim::MetresPer(likely.unit), 4) + " m across), not " +
                   sim::LengthUnitName(scene.units) + " (set the scene's units)";
      }
      warnings.push_back(warning);
    }
    std::string pieces = "-";
    if (part.collision_source != sim::CollisionSource::kDecompose) {
      pieces = std::to_string(part.collision_shapes.size());
    } else if (options.decompose) {
      const parts::Decomposition& result = decomposed[i];
      pieces = std::to_string(result.pieces.size());
      // As the replay does (sim::PartCollisionShapes): a piece without volume is left out.
      const auto flat =
          std::count_if(result.pieces.begin(), result.pieces.end(),
                        [](const auto& p) { return !parts::SpansVolume(p.points_P); });
      if (flat > 0) {
        warnings.push_back(std::to_string(flat) + " flat convex piece(s) of the decomposition left out");
      }
      if (result.fidelity.work_budget_exhausted) {
        warnings.push_back("decomposition stopped at its work budget (volume error " +
                           Significant(100 * result.fidelity.volume_error, 6) + "%)");
      } else if (!result.fidelity.threshold_met) {
        warnings.push_back("decomposition did not reach its concavity threshold (volume error " +
                           Significant(100 * result.fidelity.volume_error, 6) + "%)");
      }
    }
    std::cout << Cell(part.id, 18) << Cell(std::to_string(part.mesh_report.triangle_count), 10)
              << Cell(Significant(part.mass.volume_m3 * 1e6, 6), 12) << Cell(Significant(part.mass.mass_kg, 6), 10)
              << Cell(sim::CollisionSourceName(part.collision_source), 11) << Cell(pieces, 7)
              << Cell(std::to_string(part.frames.size()), 7) << (warnings.empty() ? "-" : std::to_string(warnings.size()))
              << "\n";
    for (const std::string& w : warnings) std::cout << "  warning: " << part.id << ": " << w << "\n";
    warning_count += static_cast<int>(warnings.size());
  }
  if (scene.robot) {
    // The robot as plan moves it: every moving link's collision geometry read and checked.
    const sim::ReplayRobot robot = sim::MakeReplayRobot(*scene.robot);
    std::cout << "robot " << scene.robot->urdf_path << " (tcp " << scene.robot->tcp_link << ", "
              << robot.links.size() << " moving links with collision geometry)\n";
  }
  if (!scene.keyframes_path.empty()) std::cout << "keyframes " << scene.keyframes_path << "\n";
  if (!scene.trace_path.empty()) {
    if (fs::exists(scene.trace_path)) {
      sim::TraceLoadOptions trace_options;
      for (const sim::ScenePart& part : scene.parts) trace_options.known_parts.push_back(part.id);
      if (scene.robot) trace_options.max_finger_opening_m = scene.robot->gripper_opening_m;
      const sim::Trace trace = sim::LoadTrace(scene.trace_path, trace_options);
      std::cout << "trace " << scene.trace_path << " (" << trace.tasks.size() << " tasks)\n";
    } else {
      std::cout << "trace " << scene.trace_path << " (not there yet: make it with `asmv trace synth`)\n";
    }
  }
  std::cout << "usable: yes (" << warning_count << " warnings)\n";
}

void RunCheck(const CheckOptions& options) {
  try {
    CheckScene(options);
  } catch (const Error&) {
    std::cout << "usable: no\n";  // the message, with file and place, goes to stderr
    throw;
  }
}

}  // namespace

void AddSceneCommands(CLI::App& app) {
  CLI::App* scene = app.add_subcommand("scene", "Author and check scene files");
  scene->require_subcommand(1);

  auto init_options = std::make_shared<InitOptions>();
  CLI::App* init = scene->add_subcommand("init", "Write a scene with one part per mesh file");
  init->add_option("MESH", init_options->inputs, "Mesh files, or one folder of them")->required();
  init->add_option("-o,--output", init_options->output, "Scene file to write")->required();
  init->add_option("--units", init_options->units,
                   "Unit of the mesh files and the scene: m, cm, mm, or auto (inferred from the sizes)")
      ->capture_default_str();
  AddRepairOptions(init, init_options->repair, kAllRepairSteps);
  init->add_flag("--assembled", init_options->assembled,
                 "The meshes are in assembly coordinates (or --poses gives where they are): "
                 "record each part's assembled pose and infer the mates");
  init->add_option("--poses", init_options->poses,
                   "With --assembled: a YAML or JSON file of each part's assembled pose (by part "
                   "id or mesh file name), for meshes exported each in its own frame");
  init->add_option("--contact-gap", init_options->contact_gap,
                   "With --assembled: surfaces this close touch, in --units (default 0.1 mm)")
      ->check(NonNegative());
  init->add_option("--fit-clearance", init_options->fit_clearance,
                   "With --assembled: a shaft in a bore with up to this radial clearance is a "
                   "coaxial mate, in --units (default 0.75 mm)")
      ->check(NonNegative());
  init->add_option("--density", init_options->density_kg_m3, "Density of every part, kg/m^3 (steel)")
      ->capture_default_str()
      ->check(Positive());
  init->callback([init_options] { RunInit(*init_options); });

  auto check_options = std::make_shared<CheckOptions>();
  CLI::App* check = scene->add_subcommand("check", "Load a scene and report on every part");
  check->add_option("SCENE", check_options->scene, "scene.yaml")->required();
  check->add_flag("!--no-decompose", check_options->decompose,
                  "Skip the convex decomposition of parts (faster; pieces shown as -)");
  check->add_option("--jobs", check_options->jobs,
                    "Threads decomposing the parts' meshes (0: one per core); results do not depend on it")
      ->capture_default_str()
      ->check(NonNegative());
  AddRepairOptions(check, check_options->repair, "none");
  check->callback([check_options] { RunCheck(*check_options); });
}

}  // namespace asmv::cli
