#include "cairn/dds/participant.h"

#include <typeinfo>

#include <fastdds/dds/core/status/LivelinessChangedStatus.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <fastrtps/utils/IPLocator.h>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include "cairn/core/error.h"
#include "cairn/dds/qos_file.h"
#include "encapsulation.h"
#include "liveliness_assertion.h"

namespace cairn::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

std::int64_t toNs(const eprosima::fastrtps::rtps::Time_t& t) {
  return static_cast<std::int64_t>(t.seconds()) * 1'000'000'000 + t.nanosec();
}

std::string policyName(fdds::QosPolicyId_t id) {
  switch (id) {
    case fdds::DURABILITY_QOS_POLICY_ID:
      return "durability";
    case fdds::DEADLINE_QOS_POLICY_ID:
      return "deadline";
    case fdds::LIVELINESS_QOS_POLICY_ID:
      return "liveliness";
    case fdds::RELIABILITY_QOS_POLICY_ID:
      return "reliability";
    case fdds::OWNERSHIP_QOS_POLICY_ID:
      return "ownership";
    case fdds::DATAREPRESENTATION_QOS_POLICY_ID:
      return "data_representation";
    default:
      return "policy " + std::to_string(static_cast<int>(id));
  }
}

template <class Pred>
bool waitFor(Pred pred, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!pred()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

void addSecurityProperties(const SecuritySettings& s, fdds::DomainParticipantQos* qos) {
  auto& props = qos->properties().properties();
  // Fast DDS takes "file://" followed by the path (absolute or relative to the working dir).
  auto file = [](const std::string& path) { return "file://" + path; };
  props.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", file(s.identity_ca));
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate",
                     file(s.identity_certificate));
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", file(s.private_key));
  props.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca",
                     file(s.permissions_ca));
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", file(s.governance));
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions",
                     file(s.permissions));
  props.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace

void loadQosProfiles(const std::string& requested) {
  const std::string path = requested.empty() ? defaultQosProfilesFile() : requested;
  static std::mutex mutex;
  static std::set<std::string> loaded;
  std::lock_guard<std::mutex> lock(mutex);
  if (loaded.count(path)) return;
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  ReturnCode_t rc;
  if (path.empty()) {
    const char* xml = builtinQosProfiles();
    rc = factory->load_XML_profiles_string(xml, std::strlen(xml));
    throwInputErrorUnless(rc == ReturnCode_t::RETCODE_OK,
                          "the built-in QoS profiles were rejected by Fast DDS");
  } else {
    throwInputErrorUnless(std::ifstream(path).good(),
                          "QoS profiles '" + path + "': cannot be read");
    rc = factory->load_XML_profiles_file(path);
    throwInputErrorUnless(rc == ReturnCode_t::RETCODE_OK,
                          "QoS profiles '" + path + "': rejected by Fast DDS (see its log)");
  }
  loaded.insert(path);
}

Participant::Participant(const DdsSettings& settings, const std::string& name)
    : settings_(settings), name_(name) {
  std::string why;
  if (!settings.isValid(&why)) throw InputError(why);
  loadQosProfiles(settings.qos_profiles);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(settings.participant_profile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    throw InputError("participant profile '" + settings.participant_profile +
                     "' is not in the QoS profiles");
  }
  qos.name(name);
  for (const std::string& peer : settings.initial_peers) {
    // Port 0: Fast DDS fills in the domain's discovery ports of the first participant ids.
    eprosima::fastrtps::rtps::Locator_t locator;
    locator.kind = LOCATOR_KIND_UDPv4;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(locator, peer);
    qos.wire_protocol().builtin.initialPeersList.push_back(locator);
  }
  if (settings.security.enabled) addSecurityProperties(settings.security, &qos);
  participant_ = factory->create_participant(settings.domain_id, qos);
  if (!participant_) {
    throw DdsError("cannot create the DDS participant '" + name + "' in domain " +
                   std::to_string(settings.domain_id) +
                   (settings.security.enabled ? " (security enabled: check the certificates, "
                                                "governance and permissions)"
                                              : ""));
  }
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw DdsError("cannot create the publisher / subscriber of '" + name + "'");
  }
}

Participant::~Participant() {
  if (!participant_) return;
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic* Participant::topic(const std::string& topic_name, fdds::TopicDataType* type) {
  fdds::TypeSupport support(type);  // owns `type`
  const std::string type_name = support.get_type_name();
  if (const fdds::TypeSupport registered = participant_->find_type(type_name); registered.get()) {
    if (typeid(*registered.get()) != typeid(*type)) {
      throw DdsError("type " + type_name + " is registered in this participant with another "
                     "implementation (" + typeid(*registered.get()).name() + ")");
    }
  } else {
    if (support.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      throw DdsError("cannot register type " + type_name);
    }
  }
  if (fdds::TopicDescription* d = participant_->lookup_topicdescription(topic_name)) {
    auto* t = dynamic_cast<fdds::Topic*>(d);
    if (!t || t->get_type_name() != type_name) {
      throw DdsError("topic " + topic_name + " exists with another type");
    }
    return t;
  }
  fdds::Topic* t = participant_->create_topic(topic_name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (!t) throw DdsError("cannot create topic " + topic_name + " of type " + type_name);
  return t;
}

// ---------------------------------------------------------------------------------------------
class WriterBase::Listener : public fdds::DataWriterListener {
 public:
  explicit Listener(EndpointEvents events) : events_(std::move(events)) {}
  void on_publication_matched(fdds::DataWriter*,
                              const fdds::PublicationMatchedStatus& status) override {
    matched_ = status.current_count;
    if (events_.matched) events_.matched(status.current_count);
  }
  void on_offered_deadline_missed(fdds::DataWriter*,
                                  const fdds::OfferedDeadlineMissedStatus& status) override {
    if (events_.deadline_missed) events_.deadline_missed(status.total_count);
  }
  void on_liveliness_lost(fdds::DataWriter*, const fdds::LivelinessLostStatus& status) override {
    if (events_.liveliness) events_.liveliness(-1, status.total_count);
  }
  void on_offered_incompatible_qos(fdds::DataWriter*,
                                   const fdds::OfferedIncompatibleQosStatus& status) override {
    if (events_.incompatible_qos) events_.incompatible_qos(policyName(status.last_policy_id));
  }
  std::atomic<int> matched_{0};

 private:
  EndpointEvents events_;
};

WriterBase::WriterBase(Participant& participant, const std::string& topic_name,
                       fdds::TopicDataType* type, const std::string& profile,
                       EndpointEvents events)
    : participant_(participant), topic_name_(topic_name),
      listener_(std::make_unique<Listener>(std::move(events))) {
  fdds::Topic* topic = participant.topic(topic_name, type);
  fdds::DataWriterQos qos;
  if (participant.publisher()->get_datawriter_qos_from_profile(profile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    throw DdsError("data writer profile '" + profile + "' is not in the QoS profiles");
  }
  writer_ = participant.publisher()->create_datawriter(topic, qos, listener_.get(),
                                                       fdds::StatusMask::all());
  if (!writer_) throw DdsError("cannot create the writer of " + topic_name);
  const fdds::LivelinessQosPolicy& l = qos.liveliness();
  auto ns = [](const eprosima::fastrtps::Duration_t& d) -> std::int64_t {
    return d == eprosima::fastrtps::c_TimeInfinite ? -1 : d.to_ns();
  };
  const auto period = detail::LivelinessAssertion::periodFor(
      l.kind == fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS, ns(l.lease_duration),
      ns(l.announcement_period));
  if (period.count() > 0) {
    liveliness_ = std::make_unique<detail::LivelinessAssertion>(writer_, period);
  }
}

WriterBase::~WriterBase() {
  liveliness_.reset();  // no assertion into a deleted writer
  if (writer_) {
    writer_->set_listener(nullptr);
    participant_.publisher()->delete_datawriter(writer_);
  }
}

int WriterBase::matched() const { return listener_->matched_.load(); }

bool WriterBase::waitForMatched(int count, std::chrono::milliseconds timeout) const {
  return waitFor([&] { return matched() >= count; }, timeout);
}

bool WriterBase::waitForAcknowledgments(std::chrono::milliseconds timeout) const {
  const double s = std::chrono::duration<double>(timeout).count();
  return writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(s)) ==
         ReturnCode_t::RETCODE_OK;
}

bool WriterBase::writeRaw(void* sample) { return writer_->write(sample); }

// ---------------------------------------------------------------------------------------------
namespace {
// GuardedType's refusals on this thread since the listener last collected them.
thread_local std::vector<std::string> refused_payloads;
}  // namespace

void detail::notePayloadRefused(const eprosima::fastrtps::rtps::SerializedPayload_t& payload,
                                const char* type_name, const char* what) {
  std::string reason = std::string(type_name) + ": " + std::to_string(payload.length) +
                       "-byte payload refused (" + what + ")";
  if (payload.length >= 2) {
    const unsigned kind = (static_cast<unsigned>(payload.data[0]) << 8) | payload.data[1];
    char hex[8];
    std::snprintf(hex, sizeof(hex), "0x%04x", kind);
    reason += std::string("; encapsulation ") + hex + " (" + detail::encapsulationName(kind) + ")";
  }
  refused_payloads.push_back(std::move(reason));
}

class ReaderBase::Listener : public fdds::DataReaderListener {
 public:
  Listener(fdds::TopicDataType* type, RawCallback callback, EndpointEvents events)
      : type_(type), callback_(std::move(callback)), events_(std::move(events)),
        sample_(type->createData()) {}
  ~Listener() override { type_->deleteData(sample_); }

  void on_data_available(fdds::DataReader* reader) override {
    std::lock_guard<std::mutex> lock(mutex_);
    fdds::SampleInfo info;
    refused_payloads.clear();
    while (true) {
      // A take deserializes on this thread, skipping (and dropping) what the type refuses.
      const bool taken = reader->take_next_sample(sample_, &info) == ReturnCode_t::RETCODE_OK;
      reportRefusals();
      if (!taken) break;
      if (!info.valid_data) continue;
      SampleMeta meta;
      meta.source_timestamp_ns = toNs(info.source_timestamp);
      meta.reception_timestamp_ns = toNs(info.reception_timestamp);
      // InstanceHandleValue_t holds 16 octets (the writer's GUID) and converts to octet*.
      const eprosima::fastrtps::rtps::octet* handle = info.publication_handle.value;
      std::memcpy(meta.writer.data(), handle, meta.writer.size());
      callback_(sample_, meta);
    }
  }
  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& status) override {
    matched_ = status.current_count;
    if (events_.matched) events_.matched(status.current_count);
  }
  void on_requested_deadline_missed(fdds::DataReader*,
                                    const fdds::RequestedDeadlineMissedStatus& status) override {
    if (events_.deadline_missed) events_.deadline_missed(status.total_count);
  }
  void on_liveliness_changed(fdds::DataReader*,
                             const fdds::LivelinessChangedStatus& status) override {
    if (events_.liveliness) events_.liveliness(status.alive_count, status.not_alive_count);
  }
  void on_requested_incompatible_qos(fdds::DataReader*,
                                     const fdds::RequestedIncompatibleQosStatus& status) override {
    if (events_.incompatible_qos) events_.incompatible_qos(policyName(status.last_policy_id));
  }
  void on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& status) override {
    if (events_.sample_lost) events_.sample_lost(status.total_count);
  }
  std::atomic<int> matched_{0};

 private:
  void reportRefusals() {
    if (refused_payloads.empty()) return;
    std::vector<std::string> refused;
    refused.swap(refused_payloads);
    if (!events_.payload_refused) return;
    for (const std::string& reason : refused) events_.payload_refused(reason);
  }

  fdds::TopicDataType* type_;  // owned by the participant's TypeSupport
  RawCallback callback_;
  EndpointEvents events_;
  void* sample_;
  std::mutex mutex_;
};

ReaderBase::ReaderBase(Participant& participant, const std::string& topic_name,
                       fdds::TopicDataType* type, const std::string& profile,
                       RawCallback callback, EndpointEvents events)
    : participant_(participant), topic_name_(topic_name) {
  fdds::Topic* topic = participant.topic(topic_name, type);
  // The registered type (possibly registered earlier by another endpoint) makes the samples.
  fdds::TypeSupport registered = participant.get()->find_type(topic->get_type_name());
  listener_ = std::make_unique<Listener>(registered.get(), std::move(callback), std::move(events));
  fdds::DataReaderQos qos;
  if (participant.subscriber()->get_datareader_qos_from_profile(profile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    throw DdsError("data reader profile '" + profile + "' is not in the QoS profiles");
  }
  reader_ = participant.subscriber()->create_datareader(topic, qos, listener_.get(),
                                                        fdds::StatusMask::all());
  if (!reader_) throw DdsError("cannot create the reader of " + topic_name);
}

ReaderBase::~ReaderBase() {
  if (reader_) {
    reader_->set_listener(nullptr);
    participant_.subscriber()->delete_datareader(reader_);
  }
}

int ReaderBase::matched() const { return listener_->matched_.load(); }

bool ReaderBase::waitForMatched(int count, std::chrono::milliseconds timeout) const {
  return waitFor([&] { return matched() >= count; }, timeout);
}

}  // namespace cairn::dds
