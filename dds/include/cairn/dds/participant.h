#pragma once
/// @file
/// A thin layer over Fast DDS 2.9 for cairn's components, tests and benchmarks: a participant
/// made from the QoS profiles (config/cairn_qos.xml) and the DdsSettings, and typed writers and
/// readers on generated types (cairn::msgs). This is the DDS edge: Fast DDS types appear here
/// and in apps/, never in the core, perception, reasoning or planner libraries.
///
/// Callbacks of readers and the event callbacks run on Fast DDS's listener threads; they must
/// be quick and thread-safe (components hand samples to their own worker threads).

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <fastcdr/exceptions/Exception.h>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "cairn/dds/dds_settings.h"

namespace eprosima::fastrtps::rtps {
struct SerializedPayload_t;
}  // namespace eprosima::fastrtps::rtps

namespace eprosima::fastdds::dds {
class DomainParticipant;
class Publisher;
class Subscriber;
class Topic;
class TopicDataType;
class DataWriter;
class DataReader;
}  // namespace eprosima::fastdds::dds

namespace cairn::dds {

namespace detail {
class LivelinessAssertion;
}  // namespace detail

/// A DDS entity could not be created (ports taken, profile unknown, security files rejected).
class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The text of config/cairn_qos.xml, built into cairn.
const char* builtinQosProfiles();

/// Loads QoS profiles once per process: the file `path`; when `path` is empty, the file of
/// defaultQosProfilesFile() (cairn/dds/qos_file.h: $CAIRN_QOS_FILE or the installed copy), else
/// the built-in copy. Loading the same source again does nothing.
/// @throws InputError when the file is missing or Fast DDS rejects it.
void loadQosProfiles(const std::string& path);

/// Writer/reader status events (all optional).
struct EndpointEvents {
  std::function<void(int current)> matched;            ///< matched peers changed
  std::function<void(int total)> deadline_missed;      ///< offered / requested deadline missed
  /// Reader: writers alive / not alive changed. Writer: liveliness lost (alive = -1).
  std::function<void(int alive, int not_alive)> liveliness;
  std::function<void(const std::string& policy)> incompatible_qos;  ///< a peer did not match
  std::function<void(int total)> sample_lost;          ///< reader: samples lost (best effort)
  /// Reader: a payload its type could not read (GuardedType: a foreign encapsulation such as
  /// XCDR2, malformed or truncated CDR), dropped; `reason` names the problem. Runs on the
  /// listener thread, before the next sample's callback.
  std::function<void(const std::string& reason)> payload_refused;
};

/// One participant with one publisher and one subscriber.
class Participant {
 public:
  /// Loads the profiles (loadQosProfiles(settings.qos_profiles)) and creates the participant of
  /// `settings.participant_profile` in `settings.domain_id`, named `name`, with DDS Security
  /// when `settings.security.enabled`.
  /// @throws InputError for invalid settings; DdsError when Fast DDS refuses.
  Participant(const DdsSettings& settings, const std::string& name);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  const DdsSettings& settings() const { return settings_; }
  const std::string& name() const { return name_; }
  eprosima::fastdds::dds::DomainParticipant* get() const { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() const { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() const { return subscriber_; }

  /// The topic `topic_name` of the type `type` (takes ownership of `type`; registers it on
  /// first use and reuses the topic when it exists). A type name is registered once per
  /// participant: a second type of that name must be of the same class (the generated
  /// SupportGraphPubSubType and SupportGraphWireType share a name, not their samples).
  /// @throws DdsError.
  eprosima::fastdds::dds::Topic* topic(const std::string& topic_name,
                                       eprosima::fastdds::dds::TopicDataType* type);

 private:
  DdsSettings settings_;
  std::string name_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
};

/// Metadata of a received sample.
struct SampleMeta {
  std::int64_t source_timestamp_ns = 0;     ///< writer's clock
  std::int64_t reception_timestamp_ns = 0;  ///< reader's clock
  std::array<std::uint8_t, 16> writer{};    ///< the writer's instance handle (its GUID)
};

namespace detail {
/// Records on this thread that `type_name`'s deserializer refused `payload` (GuardedType); the
/// reader's listener reports the records after each take.
void notePayloadRefused(const eprosima::fastrtps::rtps::SerializedPayload_t& payload,
                        const char* type_name, const char* what);
}  // namespace detail

/// A generated type whose deserialize() refuses the payloads Fast CDR throws on (an
/// encapsulation other than CDR, e.g. XCDR2 from a newer peer; a boolean byte other than 0 or 1)
/// instead of letting the exception escape: the generated code catches only a short buffer, and
/// an exception in Fast DDS's take would end the process. Fast DDS drops a refused sample;
/// Writer and Reader use this class for every generated type (one class per type name in a
/// participant). A refused payload is reported to the reader that took it (its EndpointEvents'
/// payload_refused): Fast DDS deserializes inside the reader's take, on the taking thread.
template <class PubSubType>
class GuardedType : public PubSubType {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      if (PubSubType::deserialize(payload, data)) return true;
      detail::notePayloadRefused(*payload, this->getName(), "truncated or malformed CDR");
    } catch (const eprosima::fastcdr::exception::Exception& e) {
      detail::notePayloadRefused(*payload, this->getName(), e.what());
    }
    return false;
  }
};

namespace detail {
template <class T, class = void>
struct ValidatesPayload : std::false_type {};
template <class T>
struct ValidatesPayload<T, std::void_t<decltype(T::kValidatesPayload)>>
    : std::bool_constant<T::kValidatesPayload> {};
}  // namespace detail

/// The class a Writer / Reader of `PubSubType` registers: GuardedType of a generated type; a
/// type that reads its payload itself without throwing (`static constexpr bool
/// kValidatesPayload = true`, e.g. SupportGraphWireType) as it is.
template <class PubSubType>
using EndpointType = std::conditional_t<detail::ValidatesPayload<PubSubType>::value, PubSubType,
                                        GuardedType<PubSubType>>;

/// Untyped writer (see Writer). A writer whose profile has MANUAL_BY_TOPIC liveliness with a
/// finite lease (cairn_result_writer) is asserted by a thread of its own every announcement
/// period while it exists, so it is alive exactly while its process runs.
class WriterBase {
 public:
  WriterBase(Participant& participant, const std::string& topic_name,
             eprosima::fastdds::dds::TopicDataType* type, const std::string& profile,
             EndpointEvents events);
  ~WriterBase();
  WriterBase(const WriterBase&) = delete;
  WriterBase& operator=(const WriterBase&) = delete;

  /// Number of matched readers.
  int matched() const;
  /// Waits until at least `count` readers match; false on timeout.
  bool waitForMatched(int count, std::chrono::milliseconds timeout) const;
  /// Waits until every matched reliable reader acknowledged what was written; false on timeout.
  bool waitForAcknowledgments(std::chrono::milliseconds timeout) const;
  const std::string& topicName() const { return topic_name_; }

 protected:
  bool writeRaw(void* sample);

 private:
  class Listener;
  Participant& participant_;
  std::string topic_name_;
  std::unique_ptr<Listener> listener_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  /// Asserts a MANUAL_BY_TOPIC writer's liveliness periodically (liveliness_assertion.h).
  std::unique_ptr<detail::LivelinessAssertion> liveliness_;
};

/// A typed writer on a generated type (`PubSubType` is the generated XPubSubType).
template <class PubSubType>
class Writer : public WriterBase {
 public:
  using Message = typename PubSubType::type;
  /// @throws DdsError when the writer cannot be created (unknown profile, ...).
  Writer(Participant& participant, const std::string& topic_name, const std::string& profile,
         EndpointEvents events = {})
      : WriterBase(participant, topic_name, new EndpointType<PubSubType>(), profile,
                   std::move(events)) {}
  /// The same with a type made by the caller (one with settings of its own).
  Writer(Participant& participant, const std::string& topic_name, const std::string& profile,
         EndpointEvents events, std::unique_ptr<PubSubType> type)
      : WriterBase(participant, topic_name, type.release(), profile, std::move(events)) {}
  /// Publishes `message`; false when Fast DDS refuses.
  bool write(const Message& message) { return writeRaw(const_cast<Message*>(&message)); }
};

/// Untyped reader (see Reader).
class ReaderBase {
 public:
  /// Receives each valid sample (the sample storage is reused after the call).
  using RawCallback = std::function<void(void* sample, const SampleMeta& meta)>;

  ReaderBase(Participant& participant, const std::string& topic_name,
             eprosima::fastdds::dds::TopicDataType* type, const std::string& profile,
             RawCallback callback, EndpointEvents events);
  ~ReaderBase();
  ReaderBase(const ReaderBase&) = delete;
  ReaderBase& operator=(const ReaderBase&) = delete;

  /// Number of matched writers.
  int matched() const;
  /// Waits until at least `count` writers match; false on timeout.
  bool waitForMatched(int count, std::chrono::milliseconds timeout) const;
  const std::string& topicName() const { return topic_name_; }

 private:
  class Listener;
  Participant& participant_;
  std::string topic_name_;
  std::unique_ptr<Listener> listener_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

/// A typed reader on a generated type: `callback(message, meta)` runs for each valid sample.
template <class PubSubType>
class Reader : public ReaderBase {
 public:
  using Message = typename PubSubType::type;
  using Callback = std::function<void(Message&& message, const SampleMeta& meta)>;
  /// @throws DdsError when the reader cannot be created.
  Reader(Participant& participant, const std::string& topic_name, const std::string& profile,
         Callback callback, EndpointEvents events = {})
      : Reader(participant, topic_name, profile, std::move(callback), std::move(events),
               std::make_unique<EndpointType<PubSubType>>()) {}
  /// The same with a type made by the caller (e.g. SupportGraphWireType with the reader's
  /// MessageLimits). The participant's registered type makes the samples: when the type name
  /// is registered already it must be of the same class (else DdsError).
  Reader(Participant& participant, const std::string& topic_name, const std::string& profile,
         Callback callback, EndpointEvents events, std::unique_ptr<PubSubType> type)
      : ReaderBase(
            participant, topic_name, type.release(), profile,
            [cb = std::move(callback)](void* sample, const SampleMeta& meta) {
              cb(std::move(*static_cast<Message*>(sample)), meta);
            },
            std::move(events)) {}
};

}  // namespace cairn::dds
