/// @file
/// The frame loop's newest frame, handed to the page's streams: the loop overwrites it (a copy
/// into buffers sized once, under a mutex held for that copy only) and never waits for a reader;
/// each stream takes the newest frame when it can. A slow browser misses frames, the animation
/// never does.
#pragma once

#include <array>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <vector>

namespace live {

/// One animated frame as the page sees it.
struct LiveFrame {
  long number = -1;            ///< the tool's frame count, from 0 (the record's `frame`)
  const char* state = "";      ///< "calibrating", "live", "held" (a refused face) or "lost" (a static string)
  double received_ms = 0;      ///< when its packet came, wall-clock milliseconds since 1970
  double animate_us = 0;       ///< the rig's step
  double in_out_us = 0;        ///< packet received to frame out (decode, step, parameters)
  std::array<float, 17> parameters{};
  std::vector<float> sketch;   ///< x, y per sketch point, the target's pixels
};

class FrameSlot {
 public:
  explicit FrameSlot(std::size_t sketch_floats) { frame_.sketch.resize(sketch_floats); }

  /// The frame loop: replaces the newest frame (same sizes: no allocation) and wakes the streams.
  void publish(const LiveFrame& f) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      frame_.number = f.number, frame_.state = f.state, frame_.received_ms = f.received_ms;
      frame_.animate_us = f.animate_us, frame_.in_out_us = f.in_out_us, frame_.parameters = f.parameters;
      std::copy(f.sketch.begin(), f.sketch.end(), frame_.sketch.begin());
      ++sequence_;
    }
    changed_.notify_all();
  }

  /// A stream: waits up to `timeout` for a frame newer than `seen` (or close()); true with the
  /// frame copied into `out` and `seen` advanced, false on timeout or when closed.
  bool wait_newer(std::uint64_t& seen, LiveFrame& out, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!changed_.wait_for(lock, timeout, [&] { return closed_ || sequence_ > seen; }) || closed_) return false;
    out = frame_;
    seen = sequence_;
    return true;
  }

  /// Ends every stream's wait (the tool is stopping).
  void close() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      closed_ = true;
    }
    changed_.notify_all();
  }
  bool closed() {
    std::lock_guard<std::mutex> lock(mutex_);
    return closed_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  LiveFrame frame_;
  std::uint64_t sequence_ = 0;
  bool closed_ = false;
};

}  // namespace live
