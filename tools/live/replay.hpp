/// @file
/// netsketch-live --replay: a track file sent as OpenSeeFace packets to the tool's own port, at
/// the track's frame rate, so a recorded performance plays exactly as a live tracker would send
/// it (through the socket, the decoder and the iBUG 68 mapping).
#pragma once

#include "common/udp.hpp"

#include <netsketch/io/openseeface.hpp>
#include <netsketch/io/track.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

namespace live {

/// Sends `track` to 127.0.0.1:port from its own thread: frame number n at n / fps seconds after
/// start() plus `delay` (a frame the tracker lost is a gap, no packet, as OpenSeeFace sends none
/// without a face). Each packet is one face of 1785 bytes: the points (ibug68_to_openseeface),
/// success 1, full confidence, the tracker time n / fps, the image size the track's extent.
class Replay {
 public:
  Replay(netsketch::Track<double> track, double fps, double delay, int port)
      : track_(std::move(track)), fps_(fps), delay_(delay), port_(port) {}
  Replay(const Replay&) = delete;
  Replay& operator=(const Replay&) = delete;
  ~Replay() { stop(); }

  void start() { thread_ = std::thread([this] { run(); }); }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  /// The packets sent so far, and whether the last one has gone.
  long sent() const noexcept { return sent_; }
  long frames() const noexcept { return long(track_.size()); }
  bool finished() const noexcept { return finished_; }

 private:
  void run() {
    using clock = std::chrono::steady_clock;
    const auto begin = clock::now() + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(delay_));
    const double first = track_.empty() ? 0 : double(track_.frame(0));
    netsketch::OpenSeeFaceFace face;
    face.success = true;
    face.has_features = true;
    face.confidence.fill(1);
    unsigned char packet[netsketch::openseeface_face_bytes];
    for (Eigen::Index i = 0; i < track_.size() && !stop_; ++i) {
      const auto shape = track_.shape(i);
      if (netsketch::ibug68_to_openseeface(shape, face) != netsketch::Status::ok) continue;
      face.time = double(track_.frame(i)) / fps_;
      // The image's size is not in a track: the smallest that holds the face.
      face.width = float(std::ceil(shape.row(0).maxCoeff()) + 1);
      face.height = float(std::ceil(shape.row(1).maxCoeff()) + 1);
      const std::size_t size = netsketch::encode_openseeface(face, packet, sizeof packet);
      const auto due = begin + std::chrono::duration_cast<clock::duration>(
                                   std::chrono::duration<double>((double(track_.frame(i)) - first) / fps_));
      while (!stop_ && clock::now() < due)
        std::this_thread::sleep_for(std::min<clock::duration>(due - clock::now(), std::chrono::milliseconds(20)));
      if (!stop_ && socket_.send_to(packet, size, port_)) ++sent_;
    }
    finished_ = true;
  }

  netsketch::Track<double> track_;
  double fps_, delay_;
  int port_;
  tools::UdpSocket socket_;
  std::atomic<bool> stop_{false}, finished_{false};
  std::atomic<long> sent_{0};
  std::thread thread_;
};

}  // namespace live
