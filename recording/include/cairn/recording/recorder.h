#pragma once
/// @file
/// `cairn record` and `cairn replay` as library calls: a DDS participant that subscribes to
/// cairn's topics and writes every sample to a recording file (recording_file.h), and one that
/// publishes a recording again. Fast DDS appears only in the .cpp files (this is the DDS edge).
///
/// Topics are named relative to the topic prefix (dds_settings.h): support_graph, removal_plan,
/// grasp_schedule, task_request, cloud. Each is recorded with a pass-through type of the
/// generated type's name, so the file holds the serialized bytes exactly as received.
///
/// QoS. The recorder's readers are those of the components (config/cairn_qos.xml:
/// cairn_result_reader, cairn_request_reader, cairn_cloud_reader: RELIABLE + TRANSIENT_LOCAL,
/// so a recorder started late still gets each writer's latest sample) with history KEEP_ALL
/// instead of KEEP_LAST 1, so no received sample is replaced before it is written. Clouds are
/// BEST_EFFORT by design; a cloud recording can miss clouds. The replayer's writers use the
/// components' writer profiles (cairn_result_writer, ...), the same QoS as the live system; after
/// each sample it waits until every matched reader acknowledged it (KEEP_LAST 1 would otherwise
/// let a fast replay overwrite a sample before a reader got it).

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "cairn/dds/dds_settings.h"
#include "cairn/recording/mcap_file.h"
#include "cairn/recording/recording_file.h"

namespace cairn::recording {

/// The topics recorded by default: graph, plan and schedule.
std::vector<std::string> defaultRecordedTopics();
/// Every topic name the recorder knows (relative to the prefix).
std::vector<std::string> knownTopics();
/// The DDS type name of a known topic. @throws InputError for an unknown topic.
std::string typeNameOfTopic(const std::string& topic);

/// Records the topics of a DDS domain into a file while it lives.
class Recorder {
 public:
  /// Called for each sample after it was written (on a DDS listener thread).
  using Callback = std::function<void(const RecordedSample&)>;

  /// Subscribes to `topics` (relative names, see knownTopics()) and records into the temporary
  /// file "<path>.tmp-<pid>", which close() renames onto `path`: an existing `path` is not
  /// touched by a recorder that fails or has not closed yet (a recorder killed by SIGKILL leaves
  /// its records in the temporary file, which reads as truncated). The file is MCAP
  /// (mcap_file.h) unless `path` ends in ".rec", which keeps the cairn-recording/1 format
  /// (recording_file.h); readRecording() reads both. Settings, topics and the participant are
  /// checked before any file is created.
  /// @throws InputError for an unknown topic, invalid settings or an unwritable file;
  ///         dds::DdsError when Fast DDS refuses an entity (no file is left then).
  Recorder(const dds::DdsSettings& settings, const std::vector<std::string>& topics,
           const std::string& path, Callback callback = {});
  /// Stops the readers and closes the file (writes its trailer).
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  /// Stops recording, closes the file and renames it onto the path. Idempotent.
  /// @throws InputError on a write error (the temporary file, named in the message, keeps the
  ///         records written so far) or when the rename fails.
  void close();
  /// Samples written so far.
  std::uint64_t count() const;
  /// Writers matched on every topic so far (sum over topics).
  int matched() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Options of replay().
struct ReplayOptions {
  dds::DdsSettings dds;  ///< domain, prefix (samples go to rt/<prefix>/<topic>), profiles
  /// Playback speed: 1 keeps the recorded gaps between samples, 2 halves them; 0 publishes as
  /// fast as acknowledgments allow. >= 0.
  double rate = 1.0;
  /// How long to wait for at least `min_readers` readers on every topic before publishing.
  std::chrono::milliseconds wait_for_readers{2000};
  int min_readers = 0;
  /// How long each sample may wait for its acknowledgments.
  std::chrono::milliseconds ack_timeout{5000};
  /// Writers stay up this long after the last sample (late joiners get it: TRANSIENT_LOCAL).
  std::chrono::milliseconds hold{1000};
  /// Stops early when this returns true (e.g. a signal); may be empty.
  std::function<bool()> stop;
  /// Called after each sample handled (published or skipped): its index in the recording and
  /// the number of samples. May be empty.
  std::function<void(std::size_t index, std::size_t total)> progress;
};

/// What replay() did.
struct ReplayStats {
  std::uint64_t published = 0;
  std::uint64_t skipped = 0;  ///< samples of unknown topics or types
  std::uint64_t unacknowledged = 0;  ///< samples not acknowledged by every reader in time
};

/// Publishes the samples of `recording` again, in order (see ReplayOptions). A sample's topic
/// keeps its name relative to the recorded prefix ("rt/<old>/<name>" -> "rt/<prefix>/<name>").
/// @throws InputError for invalid options; dds::DdsError when Fast DDS refuses an entity.
ReplayStats replay(const Recording& recording, const ReplayOptions& options);

}  // namespace cairn::recording
