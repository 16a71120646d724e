#include "cairn/recording/recorder.h"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <thread>

#include "cairn/components/log.h"
#include "cairn/core/error.h"
#include "cairn/dds/message_header.h"
#include "cairn/dds/participant.h"
#include "cairn/recording/recorded_inputs.h"
#include "cairn_msgs/msg/GraspSchedulePubSubTypes.h"
#include "cairn_msgs/msg/RemovalPlanPubSubTypes.h"
#include "cairn_msgs/msg/SupportGraphPubSubTypes.h"
#include "cairn_msgs/msg/TaskRequestPubSubTypes.h"
#include "raw_type.h"
#include "sensor_msgs/msg/PointCloud2PubSubTypes.h"

namespace cairn::recording {
namespace {

namespace fdds = eprosima::fastdds::dds;

// The recorder's readers: the components' reader QoS with KEEP_ALL history (recorder.h); its
// liveliness request stays AUTOMATIC (not the components' MANUAL_BY_TOPIC) so that it matches
// writers of any liveliness kind, and it watches no liveliness.
constexpr const char* kRecordProfiles = R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <data_reader profile_name="cairn_record_result_reader">
      <topic><historyQos><kind>KEEP_ALL</kind></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>10</sec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>2</sec></lease_duration></liveliness>
      </qos>
    </data_reader>
    <data_reader profile_name="cairn_record_request_reader">
      <topic><historyQos><kind>KEEP_ALL</kind></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>
  </profiles>
</dds>
)";

void loadRecordProfiles() {
  static std::once_flag once;
  static bool ok = false;
  std::call_once(once, [] {
    ok = fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_string(
             kRecordProfiles, std::strlen(kRecordProfiles)) ==
         eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  });
  if (!ok) throw dds::DdsError("the recorder's QoS profiles were rejected by Fast DDS");
}

struct TopicInfo {
  const char* name;
  const char* type;
  const char* reader_profile;
  const char* writer_profile;
  std::uint32_t type_size;
};

template <class PubSubType>
std::uint32_t typeSize() {
  PubSubType t;
  return t.m_typeSize;
}

const std::vector<TopicInfo>& topicTable() {
  static const std::vector<TopicInfo> table = {
      {dds::kGraphTopic, kGraphType, "cairn_record_result_reader", dds::kResultWriterProfile,
       typeSize<cairn_msgs::msg::SupportGraphPubSubType>()},
      {dds::kPlanTopic, kPlanType, "cairn_record_result_reader", dds::kResultWriterProfile,
       typeSize<cairn_msgs::msg::RemovalPlanPubSubType>()},
      {dds::kScheduleTopic, kScheduleType, "cairn_record_result_reader",
       dds::kResultWriterProfile, typeSize<cairn_msgs::msg::GraspSchedulePubSubType>()},
      {dds::kRequestTopic, kRequestType, "cairn_record_request_reader",
       dds::kRequestWriterProfile, typeSize<cairn_msgs::msg::TaskRequestPubSubType>()},
      {dds::kCloudTopic, kCloudType, dds::kCloudReaderProfile, dds::kCloudWriterProfile,
       typeSize<sensor_msgs::msg::PointCloud2PubSubType>()},
  };
  return table;
}

const TopicInfo* findTopic(const std::string& name) {
  for (const TopicInfo& t : topicTable()) {
    if (name == t.name) return &t;
  }
  return nullptr;
}

std::string knownList() {
  std::string s;
  for (const TopicInfo& t : topicTable()) s += (s.empty() ? "" : ", ") + std::string(t.name);
  return s;
}

/// A writer of raw samples.
class RawWriter : public dds::WriterBase {
 public:
  RawWriter(dds::Participant& p, const std::string& topic, const TopicInfo& info)
      : WriterBase(p, topic, new detail::RawType(info.type, info.type_size), info.writer_profile,
                   {}) {}
  bool write(detail::RawSample& s) { return writeRaw(&s); }
};

/// The name of a recorded topic relative to its prefix: the part after the last '/'.
std::string relativeName(const std::string& topic) {
  const auto slash = topic.rfind('/');
  return slash == std::string::npos ? topic : topic.substr(slash + 1);
}

}  // namespace

std::vector<std::string> defaultRecordedTopics() {
  return {dds::kGraphTopic, dds::kPlanTopic, dds::kScheduleTopic};
}

std::vector<std::string> knownTopics() {
  std::vector<std::string> out;
  for (const TopicInfo& t : topicTable()) out.push_back(t.name);
  return out;
}

std::string typeNameOfTopic(const std::string& topic) {
  const TopicInfo* t = findTopic(topic);
  throwInputErrorUnless(t != nullptr,
                        "unknown topic \"" + topic + "\" (known: " + knownList() + ")");
  return t->type;
}

namespace {
bool usesOldFormat(const std::string& path) {
  return path.size() >= 4 && path.compare(path.size() - 4, 4, ".rec") == 0;
}
}  // namespace

struct Recorder::Impl {
  std::unique_ptr<dds::Participant> participant;
  std::vector<std::unique_ptr<dds::ReaderBase>> readers;
  std::unique_ptr<RecordingWriter> file;  // a ".rec" path: cairn-recording/1
  std::unique_ptr<McapWriter> mcap;       // otherwise: MCAP
  std::mutex mutex;
  std::atomic<std::uint64_t> count{0};
  Callback callback;
  std::string error;  // first write error (reported by close())
  std::string path;   // the recording's name, replaced by `temp` when closed
  std::string temp;   // what the writers write: "<path>.tmp-<pid>"

  // Closes the writers (each writes its trailer). @throws InputError on a write error.
  void closeWriters() {
    if (file) {
      std::unique_ptr<RecordingWriter> f = std::move(file);
      f->close();
    }
    if (mcap) {
      std::unique_ptr<McapWriter> m = std::move(mcap);
      m->close();
    }
  }
};

Recorder::Recorder(const dds::DdsSettings& settings, const std::vector<std::string>& topics,
                   const std::string& path, Callback callback)
    : impl_(std::make_unique<Impl>()) {
  std::string why;
  if (!settings.isValid(&why)) throw InputError("DDS settings: " + why);
  throwInputErrorUnless(!topics.empty(), "record: no topics to record");
  std::vector<const TopicInfo*> infos;
  for (const std::string& t : topics) {
    const TopicInfo* info = findTopic(t);
    throwInputErrorUnless(info != nullptr,
                          "record: unknown topic \"" + t + "\" (known: " + knownList() + ")");
    if (std::find(infos.begin(), infos.end(), info) == infos.end()) infos.push_back(info);
  }
  RecordingHeader header;
  header.created = components::utcTimestamp();
  header.domain_id = settings.domain_id;
  header.topic_prefix = settings.topic_prefix;
  for (const TopicInfo* info : infos) header.topics.push_back(settings.topic(info->name));
  // The participant first: a bad profile or QoS file is refused before `path` is touched. The
  // records go to a temporary file that close() renames onto `path` (an existing recording stays
  // as it was until then).
  std::error_code ec;
  throwInputErrorUnless(!std::filesystem::is_directory(path, ec),
                        path + ": is a directory, not a file to write");
  impl_->participant = std::make_unique<dds::Participant>(settings, "cairn-record");
  loadRecordProfiles();
  impl_->path = path;
  impl_->temp = path + ".tmp-" + std::to_string(::getpid());
  try {
    if (usesOldFormat(path)) {
      impl_->file = std::make_unique<RecordingWriter>(impl_->temp, header);
    } else {
      impl_->mcap = std::make_unique<McapWriter>(impl_->temp, header);
    }
  } catch (const InputError&) {
    std::remove(impl_->temp.c_str());
    throw InputError(path + ": cannot open for writing");
  }
  impl_->callback = std::move(callback);
  try {
    for (const TopicInfo* info : infos) {
      const std::string topic = settings.topic(info->name);
      const std::string type = info->type;
      Impl* impl = impl_.get();
      impl_->readers.push_back(std::make_unique<dds::ReaderBase>(
          *impl_->participant, topic, new detail::RawType(info->type, info->type_size),
          info->reader_profile,
          [impl, topic, type](void* data, const dds::SampleMeta& meta) {
            RecordedSample s;
            s.topic = topic;
            s.type_name = type;
            s.receive_time_ns = meta.reception_timestamp_ns > 0 ? meta.reception_timestamp_ns
                                                                : dds::nowNanoseconds();
            s.source_time_ns = meta.source_timestamp_ns;
            s.writer = meta.writer;
            s.payload = std::move(static_cast<detail::RawSample*>(data)->bytes);
            std::lock_guard<std::mutex> lock(impl->mutex);
            if (!impl->file && !impl->mcap) return;
            try {
              if (impl->file) impl->file->write(s);
              if (impl->mcap) impl->mcap->write(s);
              ++impl->count;
            } catch (const InputError& e) {
              if (impl->error.empty()) impl->error = e.what();
              return;
            }
            if (impl->callback) impl->callback(s);
          },
          dds::EndpointEvents{}));
    }
  } catch (...) {
    // A reader Fast DDS refuses: nothing of the recording is kept, `path` was not touched.
    impl_->readers.clear();
    impl_->participant.reset();
    try {
      impl_->closeWriters();
    } catch (const InputError&) {
    }
    std::remove(impl_->temp.c_str());
    throw;
  }
}

Recorder::~Recorder() {
  try {
    close();
  } catch (...) {
  }
}

void Recorder::close() {
  // Readers first: no callback runs after this.
  impl_->readers.clear();
  impl_->participant.reset();
  std::lock_guard<std::mutex> lock(impl_->mutex);
  if (!impl_->file && !impl_->mcap) return;  // closed before
  std::string error = impl_->error;
  impl_->error.clear();
  try {
    impl_->closeWriters();
  } catch (const InputError& e) {
    if (error.empty()) error = e.what();
  }
  // A failed write keeps the records so far in the temporary file, named in the error.
  if (!error.empty()) {
    throw InputError(error + " (the records written so far are in " + impl_->temp + ")");
  }
  throwInputErrorUnless(std::rename(impl_->temp.c_str(), impl_->path.c_str()) == 0,
                        impl_->path + ": cannot replace the file (the recording is in " +
                            impl_->temp + ")");
}

std::uint64_t Recorder::count() const { return impl_->count.load(); }

int Recorder::matched() const {
  int n = 0;
  for (const auto& r : impl_->readers) n += r->matched();
  return n;
}

ReplayStats replay(const Recording& recording, const ReplayOptions& options) {
  std::string why;
  if (!options.dds.isValid(&why)) throw InputError("DDS settings: " + why);
  throwInputErrorUnless(std::isfinite(options.rate) && options.rate >= 0.0,
                        "replay: rate must be >= 0");
  throwInputErrorUnless(options.min_readers >= 0, "replay: min_readers must be >= 0");
  ReplayStats stats;
  dds::Participant participant(options.dds, "cairn-replay");
  std::map<std::string, std::unique_ptr<RawWriter>> writers;  // by relative topic name
  std::vector<RawWriter*> per_sample(recording.samples.size(), nullptr);
  for (std::size_t i = 0; i < recording.samples.size(); ++i) {
    const RecordedSample& s = recording.samples[i];
    const std::string name = relativeName(s.topic);
    const TopicInfo* info = findTopic(name);
    if (info == nullptr || s.type_name != info->type) continue;
    auto& w = writers[name];
    if (!w) w = std::make_unique<RawWriter>(participant, options.dds.topic(name), *info);
    per_sample[i] = w.get();
  }
  if (options.min_readers > 0) {
    for (auto& [name, w] : writers) {
      (void)name;
      w->waitForMatched(options.min_readers, options.wait_for_readers);
    }
  } else if (!writers.empty()) {
    // Give discovery a moment so that readers already running match before the first sample.
    const auto until = std::chrono::steady_clock::now() + options.wait_for_readers;
    bool all = false;
    while (!all && std::chrono::steady_clock::now() < until) {
      all = std::all_of(writers.begin(), writers.end(),
                        [](const auto& w) { return w.second->matched() > 0; });
      if (!all) std::this_thread::sleep_for(std::chrono::milliseconds(20));
      if (options.stop && options.stop()) break;
    }
  }

  const auto start = std::chrono::steady_clock::now();
  const std::int64_t t0 =
      recording.samples.empty() ? 0 : recording.samples.front().receive_time_ns;
  for (std::size_t i = 0; i < recording.samples.size(); ++i) {
    if (options.stop && options.stop()) break;
    const RecordedSample& s = recording.samples[i];
    RawWriter* w = per_sample[i];
    if (w == nullptr) {
      ++stats.skipped;
      if (options.progress) options.progress(i, recording.samples.size());
      continue;
    }
    if (options.rate > 0.0) {
      const double gap_s = std::max<std::int64_t>(0, s.receive_time_ns - t0) * 1e-9 / options.rate;
      std::this_thread::sleep_until(start + std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                std::chrono::duration<double>(gap_s)));
    }
    detail::RawSample raw{s.payload};
    if (!w->write(raw)) {
      ++stats.skipped;
      if (options.progress) options.progress(i, recording.samples.size());
      continue;
    }
    ++stats.published;
    if (w->matched() > 0 && !w->waitForAcknowledgments(options.ack_timeout)) ++stats.unacknowledged;
    if (options.progress) options.progress(i, recording.samples.size());
  }
  const auto until = std::chrono::steady_clock::now() + options.hold;
  while (std::chrono::steady_clock::now() < until && !(options.stop && options.stop())) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return stats;
}

}  // namespace cairn::recording
