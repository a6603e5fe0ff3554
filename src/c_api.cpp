// The C interface (include/netsketch.h) over the following transfer netsketch-animate runs by
// default: DisplacementLevel, ComponentRefinementLevel<Offset>, RenderLevel, in double (what
// the tools compute, so the two agree to float rounding), behind a LiveTransfer (smoothing,
// lost faces). This file is compiled with exceptions: every set-up exception stops at the C
// boundary and becomes a status and a message; the per-frame calls are noexcept through and
// through.
#define NETSKETCH_C_BUILDING 1
#include <netsketch.h>

#include <netsketch/core/sketch.hpp>
#include <netsketch/deformation/offset.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/io/example_database_sources.hpp>
#include <netsketch/io/rig_file.hpp>
#include <netsketch/io/sketch_io.hpp>
#include <netsketch/pipeline/hierarchical_transfer.hpp>
#include <netsketch/pipeline/live_transfer.hpp>

#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using Transfer = netsketch::HierarchicalTransfer<netsketch::DisplacementLevel<double>,
                                                 netsketch::ComponentRefinementLevel<netsketch::Offset<double>>,
                                                 netsketch::RenderLevel<double>>;
using Rig = Transfer::Rig;
using Live = netsketch::LiveTransfer<Transfer>;

// The C statuses 0-10 are netsketch::Status's, so a per-frame status passes through unchanged.
static_assert(int(netsketch::Status::ok) == NETSKETCH_OK);
static_assert(int(netsketch::Status::non_finite_input) == NETSKETCH_NON_FINITE_INPUT);
static_assert(int(netsketch::Status::size_mismatch) == NETSKETCH_SIZE_MISMATCH);
static_assert(int(netsketch::Status::not_positive_semidefinite) == NETSKETCH_NOT_POSITIVE_SEMIDEFINITE);
static_assert(int(netsketch::Status::not_symmetric) == NETSKETCH_NOT_SYMMETRIC);
static_assert(int(netsketch::Status::degenerate_input) == NETSKETCH_DEGENERATE_INPUT);
static_assert(int(netsketch::Status::not_initialized) == NETSKETCH_NOT_INITIALIZED);
static_assert(int(netsketch::Status::not_converged) == NETSKETCH_NOT_CONVERGED);
static_assert(int(netsketch::Status::invalid_parameter) == NETSKETCH_INVALID_PARAMETER);
static_assert(int(netsketch::Status::overflow) == NETSKETCH_OVERFLOW);
static_assert(int(netsketch::Status::implausible_head_motion) == NETSKETCH_IMPLAUSIBLE_HEAD_MOTION);

netsketch_status to_c(netsketch::Status s) noexcept { return static_cast<netsketch_status>(s); }

// The caller's message buffer, NUL-terminated and truncated; nothing when there is none.
void write_message(char* message, std::size_t size, const char* text) noexcept {
  if (message == nullptr || size == 0) return;
  std::snprintf(message, size, "%s", text);
}

// Runs a set-up call: an exception becomes its status and its message (what()), and an engine's
// set-up error handler (errors.hpp) is not called for it.
template <typename F>
netsketch_status guarded(char* message, std::size_t size, F&& call) noexcept {
  write_message(message, size, "");
  const netsketch::error_hook::Quiet quiet;  // the caller gets the status: no handler call
  try {
    return call();
  } catch (const netsketch::parse_error& e) {
    write_message(message, size, e.what());
    return NETSKETCH_IO_ERROR;
  } catch (const std::filesystem::filesystem_error& e) {
    write_message(message, size, e.what());
    return NETSKETCH_IO_ERROR;
  } catch (const std::invalid_argument& e) {  // netsketch::invalid_argument too
    write_message(message, size, e.what());
    return NETSKETCH_INVALID_ARGUMENT;
  } catch (const std::bad_alloc&) {
    write_message(message, size, "out of memory");
    return NETSKETCH_OUT_OF_MEMORY;
  } catch (const std::exception& e) {
    write_message(message, size, e.what());
    return NETSKETCH_INTERNAL_ERROR;
  } catch (...) {
    write_message(message, size, "an unknown exception");
    return NETSKETCH_INTERNAL_ERROR;
  }
}

[[noreturn]] void invalid(const std::string& what) { throw std::invalid_argument(what); }

netsketch_stroke_range to_c(const netsketch::StrokeRange& r) noexcept {
  netsketch_stroke_range c;
  c.first = long(r.first);
  c.count = long(r.count);
  c.cubic_bezier = r.kind == netsketch::StrokeKind::cubic_bezier;
  c.closed = r.closed;
  c.width = r.width;
  c.layer = r.layer;
  return c;
}

}  // namespace

struct netsketch_rig {
  std::shared_ptr<const Rig> rig;
  std::vector<netsketch_stroke_range> ranges;
  Eigen::Matrix2Xd neutral_landmarks, neutral_sketch;  // as read (the target's pixels)
};

struct netsketch_performer {
  Live live;
  Live::Output out;  // the live transfer's output, cast into the caller's floats
};

namespace {

// The rig built from its inputs, with what the C interface hands out about it. Throws.
std::unique_ptr<netsketch_rig> make_rig(const netsketch::RigInputs<double>& in, const netsketch::TransferSettings& settings,
                                        const netsketch::Sketch<double>& sketch) {
  auto built = std::make_unique<netsketch_rig>();
  built->rig = std::make_shared<const Rig>(in, settings);
  for (const netsketch::StrokeRange& r : sketch.stroke_ranges()) built->ranges.push_back(to_c(r));
  built->neutral_landmarks = sketch.landmarks;
  built->neutral_sketch = in.sketch_points;
  return built;
}

// A baked rig of the composition this interface runs, built; `who` names the call and the file
// in the refusal of another composition. Throws.
std::unique_ptr<netsketch_rig> rig_from(const netsketch::BakedRig& baked, const std::string& who) {
  if (baked.method != "follow" || baked.levels != "1,2,3" || baked.deformation != "offset")
    throw std::invalid_argument(who + ": baked with --method " + baked.method + " --levels " + baked.levels +
                                " --deformation " + baked.deformation +
                                "; this interface runs --method follow --levels 1,2,3 --deformation offset (bake it so)");
  return make_rig(netsketch::rig_inputs(baked), baked.settings, baked.sketch);
}

// Every output a call writes, sized against the rig's; NULL with a size of 0 is "none".
bool outputs_fit(const netsketch_performer& p, const float* landmarks, std::size_t landmark_count,
                 const float* sketch, std::size_t sketch_count) noexcept {
  return landmarks != nullptr && Eigen::Index(landmark_count) == p.out.landmarks.cols() &&
         Eigen::Index(sketch_count) == p.out.sketch_points.cols() && (sketch != nullptr || sketch_count == 0);
}

void copy_out(const Live::Output& out, float* landmarks, float* sketch) noexcept {
  netsketch::map_interleaved(landmarks, out.landmarks.cols()) = out.landmarks.cast<float>();
  if (out.sketch_points.cols() > 0)
    netsketch::map_interleaved(sketch, out.sketch_points.cols()) = out.sketch_points.cast<float>();
}

}  // namespace

extern "C" {

int netsketch_c_api_version(void) { return NETSKETCH_C_API_VERSION; }
const char* netsketch_version(void) { return NETSKETCH_VERSION_STRING; }

const char* netsketch_status_string(int status) {
  switch (status) {
    case NETSKETCH_INVALID_ARGUMENT: return "invalid_argument";
    case NETSKETCH_IO_ERROR: return "io_error";
    case NETSKETCH_OUT_OF_MEMORY: return "out_of_memory";
    case NETSKETCH_INTERNAL_ERROR: return "internal_error";
    default: break;
  }
  if (status < NETSKETCH_OK || status > NETSKETCH_IMPLAUSIBLE_HEAD_MOTION) return "unknown";
  return netsketch::to_string(static_cast<netsketch::Status>(status));
}

netsketch_rig_sources netsketch_rig_sources_default(void) {
  netsketch_rig_sources s;
  s.database = nullptr;
  s.database_count = 0;
  s.sketch = nullptr;
  s.landmarks = nullptr;
  s.k = 0;
  s.lambda = 0;
  return s;
}

netsketch_performer_settings netsketch_performer_settings_default(void) {
  // LiveSettings' defaults, read once (its per-region list allocates: never again, never thrown).
  static const netsketch_performer_settings defaults = []() noexcept {
    netsketch_performer_settings s{1, 0.25, 0.5, 0.2};
    try {
      const netsketch::LiveSettings live;
      s = {live.smoothing ? 1 : 0, live.hold_seconds, live.ease_seconds, live.resume_seconds};
    } catch (...) {
      // Out of memory at the first call: the values above are LiveSettings' defaults too.
    }
    return s;
  }();
  return defaults;
}

netsketch_status netsketch_rig_build(const netsketch_rig_sources* sources, netsketch_rig** rig,
                                     char* message, size_t message_size) {
  return guarded(message, message_size, [&] {
    using std::to_string;
    if (rig == nullptr) invalid("netsketch_rig_build: rig: expected a place for the rig, got NULL");
    *rig = nullptr;
    if (sources == nullptr) invalid("netsketch_rig_build: sources: expected the rig's sources, got NULL");
    if (sources->sketch == nullptr || sources->landmarks == nullptr)
      invalid("netsketch_rig_build: sources: expected a sketch and its landmarks file, got NULL");
    if (sources->database_count > 0 && sources->database == nullptr)
      invalid("netsketch_rig_build: sources.database: NULL with a database_count of " + to_string(sources->database_count));
    if (sources->k < 0 || !(sources->lambda >= 0) || (sources->k == 0 && sources->lambda != 0)) {
      char numbers[96];
      std::snprintf(numbers, sizeof numbers, "got k %d and lambda %g", sources->k, sources->lambda);
      invalid(std::string("netsketch_rig_build: sources: expected k > 0 with lambda >= 0, or k 0 and lambda 0 "
                          "(both cross-validated), ") + numbers);
    }
    std::vector<std::string> specs;
    for (std::size_t i = 0; i < sources->database_count; ++i) {
      if (sources->database[i] == nullptr) invalid("netsketch_rig_build: sources.database[" + to_string(i) + "]: NULL");
      specs.emplace_back(sources->database[i]);
    }
    const netsketch::ExampleDatabase<double> db = netsketch::read_example_database<double>(specs);
    const netsketch::Sketch<double> sketch = netsketch::read_sketch<double>(sources->sketch, sources->landmarks);
    netsketch::RigInputs<double> in;
    in.database = &db;
    in.target_neutral = sketch.landmarks;
    in.sketch_points = sketch.stroke_points();
    netsketch::TransferSettings settings;  // netsketch-animate's defaults
    if (sources->k != 0) {
      settings.select_component_parameters = false;
      settings.component.k = sources->k;
      settings.component.lambda = sources->lambda;
    }
    *rig = make_rig(in, settings, sketch).release();
    return NETSKETCH_OK;
  });
}

netsketch_status netsketch_rig_load(const char* path, netsketch_rig** rig, char* message, size_t message_size) {
  return guarded(message, message_size, [&] {
    if (rig == nullptr) invalid("netsketch_rig_load: rig: expected a place for the rig, got NULL");
    *rig = nullptr;
    if (path == nullptr) invalid("netsketch_rig_load: path: expected a rig file, got NULL");
    if (!std::ifstream(path, std::ios::binary)) {
      write_message(message, message_size, (std::string("rig file ") + path + ": cannot open for reading").c_str());
      return NETSKETCH_IO_ERROR;
    }
    netsketch::BakedRig baked;
    std::string why;
    if (netsketch::read_rig_file(path, baked, why) != netsketch::Status::ok) {
      write_message(message, message_size, why.c_str());
      return NETSKETCH_INVALID_ARGUMENT;
    }
    *rig = rig_from(baked, std::string("netsketch_rig_load: ") + path).release();
    return NETSKETCH_OK;
  });
}

netsketch_status netsketch_rig_load_memory(const void* bytes, size_t size, netsketch_rig** rig, char* message,
                                           size_t message_size) {
  return guarded(message, message_size, [&] {
    if (rig == nullptr) invalid("netsketch_rig_load_memory: rig: expected a place for the rig, got NULL");
    *rig = nullptr;
    if (bytes == nullptr) invalid("netsketch_rig_load_memory: bytes: expected a rig file's bytes, got NULL");
    netsketch::BakedRig baked;
    std::string why;
    if (netsketch::decode_rig(static_cast<const unsigned char*>(bytes), size, baked, why) != netsketch::Status::ok) {
      write_message(message, message_size, ("netsketch_rig_load_memory: " + why).c_str());
      return NETSKETCH_INVALID_ARGUMENT;
    }
    *rig = rig_from(baked, "netsketch_rig_load_memory").release();
    return NETSKETCH_OK;
  });
}

void netsketch_rig_release(netsketch_rig* rig) { delete rig; }

size_t netsketch_rig_landmark_count(const netsketch_rig* rig) {
  return rig ? std::size_t(rig->neutral_landmarks.cols()) : 0;
}
size_t netsketch_rig_sketch_point_count(const netsketch_rig* rig) {
  return rig ? std::size_t(rig->neutral_sketch.cols()) : 0;
}
size_t netsketch_rig_stroke_count(const netsketch_rig* rig) { return rig ? rig->ranges.size() : 0; }

size_t netsketch_rig_stroke_ranges(const netsketch_rig* rig, netsketch_stroke_range* ranges, size_t capacity) {
  if (rig == nullptr) return 0;
  for (std::size_t i = 0; i < capacity && i < rig->ranges.size() && ranges != nullptr; ++i) ranges[i] = rig->ranges[i];
  return rig->ranges.size();
}

netsketch_status netsketch_rig_neutral(const netsketch_rig* rig, float* landmarks_xy, size_t landmarks,
                                       float* sketch_xy, size_t sketch_points) {
  if (rig == nullptr) return NETSKETCH_NOT_INITIALIZED;
  if ((landmarks_xy != nullptr && Eigen::Index(landmarks) != rig->neutral_landmarks.cols()) ||
      (sketch_xy != nullptr && Eigen::Index(sketch_points) != rig->neutral_sketch.cols()))
    return NETSKETCH_SIZE_MISMATCH;
  if (landmarks_xy != nullptr)
    netsketch::map_interleaved(landmarks_xy, rig->neutral_landmarks.cols()) = rig->neutral_landmarks.cast<float>();
  if (sketch_xy != nullptr && sketch_points > 0)
    netsketch::map_interleaved(sketch_xy, rig->neutral_sketch.cols()) = rig->neutral_sketch.cast<float>();
  return NETSKETCH_OK;
}

netsketch_status netsketch_performer_create(const netsketch_rig* rig, const float* neutral_xy, size_t landmarks,
                                            const netsketch_performer_settings* settings,
                                            netsketch_performer** performer, char* message, size_t message_size) {
  if (performer != nullptr) *performer = nullptr;
  if (rig == nullptr) {
    write_message(message, message_size, "netsketch_performer_create: rig: expected a built rig, got NULL");
    return NETSKETCH_NOT_INITIALIZED;
  }
  return guarded(message, message_size, [&] {
    if (performer == nullptr) invalid("netsketch_performer_create: performer: expected a place for it, got NULL");
    if (neutral_xy == nullptr) invalid("netsketch_performer_create: neutral_xy: expected 2 x 68 floats, got NULL");
    if (Eigen::Index(landmarks) != rig->neutral_landmarks.cols())
      invalid("netsketch_performer_create: landmarks: expected " + std::to_string(rig->neutral_landmarks.cols()) +
              ", got " + std::to_string(landmarks));
    const netsketch_performer_settings s = settings ? *settings : netsketch_performer_settings_default();
    netsketch::LiveSettings live;
    live.smoothing = s.smoothing != 0;
    live.hold_seconds = s.hold_seconds;
    live.ease_seconds = s.ease_seconds;
    live.resume_seconds = s.resume_seconds;
    auto made = std::make_unique<netsketch_performer>();
    const Eigen::Matrix2Xd neutral = netsketch::map_interleaved(neutral_xy, Eigen::Index(landmarks)).cast<double>();
    made->live.prepare(rig->rig, neutral, {}, live);  // checks the timings, naming them
    made->out = made->live.make_output();
    *performer = made.release();
    return NETSKETCH_OK;
  });
}

void netsketch_performer_release(netsketch_performer* performer) { delete performer; }

netsketch_status netsketch_performer_step(netsketch_performer* p, const float* landmarks_xy, size_t landmarks,
                                          double time, float* out_landmarks_xy, size_t out_landmarks,
                                          float* out_sketch_xy, size_t out_sketch_points) {
  if (p == nullptr) return NETSKETCH_NOT_INITIALIZED;
  if (landmarks_xy == nullptr || Eigen::Index(landmarks) != p->out.landmarks.cols() ||
      !outputs_fit(*p, out_landmarks_xy, out_landmarks, out_sketch_xy, out_sketch_points))
    return NETSKETCH_SIZE_MISMATCH;
  const netsketch::Status s =
      p->live.step(netsketch::map_interleaved(landmarks_xy, Eigen::Index(landmarks)).cast<double>(), time, p->out);
  // The live transfer writes its output on every status but these (the held or easing face).
  if (s != netsketch::Status::not_initialized && s != netsketch::Status::size_mismatch &&
      s != netsketch::Status::invalid_parameter)
    copy_out(p->out, out_landmarks_xy, out_sketch_xy);
  return to_c(s);
}

netsketch_status netsketch_performer_lost(netsketch_performer* p, double time, float* out_landmarks_xy,
                                          size_t out_landmarks, float* out_sketch_xy, size_t out_sketch_points) {
  if (p == nullptr) return NETSKETCH_NOT_INITIALIZED;
  if (!outputs_fit(*p, out_landmarks_xy, out_landmarks, out_sketch_xy, out_sketch_points))
    return NETSKETCH_SIZE_MISMATCH;
  const netsketch::Status s = p->live.lost(time, p->out);
  if (s == netsketch::Status::ok) copy_out(p->out, out_landmarks_xy, out_sketch_xy);
  return to_c(s);
}

netsketch_status netsketch_performer_recalibrate(netsketch_performer* p, const float* rest_xy, size_t landmarks) {
  if (p == nullptr) return NETSKETCH_NOT_INITIALIZED;
  if (rest_xy == nullptr || Eigen::Index(landmarks) != p->out.landmarks.cols()) return NETSKETCH_SIZE_MISMATCH;
  return to_c(p->live.recalibrate(netsketch::map_interleaved(rest_xy, Eigen::Index(landmarks)).cast<double>()));
}

}  // extern "C"
