#include "talus/bus.hpp"

#include <ActuatorCommandTypeObject.h>
#include <CommonTypeObject.h>
#include <ControllerStateTypeObject.h>
#include <HeartbeatTypeObject.h>
#include <OperatorRequestTypeObject.h>
#include <SafetyStatusTypeObject.h>
#include <SensorSampleTypeObject.h>

#include <algorithm>
#include <cstring>
#include <fstream>

#include <fastdds/rtps/transport/UDPTransportDescriptor.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <spdlog/spdlog.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include "talus/clock.hpp"
#include "talus/dds_security.hpp"
#include "talus/participant_id.hpp"

namespace talus::bus {
namespace {

using eprosima::fastrtps::types::ReturnCode_t;

// The contracts' TypeObjects, registered with this process's TypeObjectFactory once (the
// generated types look them up on construction). They are not announced in discovery
// (register_type_support says why).
void register_type_objects() {
  static std::once_flag once;
  std::call_once(once, [] {
    registerCommonTypes();
    registerSensorSampleTypes();
    registerActuatorCommandTypes();
    registerControllerStateTypes();
    registerSafetyStatusTypes();
    registerOperatorRequestTypes();
    registerHeartbeatTypes();
  });
}

// Profiles are loaded once per process; loading the same file twice is harmless for Fast
// DDS but a second, different file would be surprising, so we remember which one.
void load_profiles(const std::string& file) {
  static std::mutex m;
  static std::string loaded;
  std::lock_guard<std::mutex> lock(m);
  if (loaded == file) return;
  if (!loaded.empty()) throw DdsError("DDS profiles already loaded from " + loaded + ", refusing " + file);
  if (fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(file) != ReturnCode_t::RETCODE_OK) {
    throw DdsError(file + ": Fast DDS could not load these XML profiles (see the Fast DDS error above)");
  }
  loaded = file;
}

WriterId to_writer_id(const eprosima::fastrtps::rtps::GUID_t& g) {
  WriterId w;
  std::memcpy(w.bytes.data(), g.guidPrefix.value, 12);
  std::memcpy(w.bytes.data() + 12, g.entityId.value, 4);
  return w;
}

// InstanceHandle_t of a matched writer = its GUID's 16 bytes.
WriterId to_writer_id(const fdds::InstanceHandle_t& h) {
  WriterId w;
  std::memcpy(w.bytes.data(), h.value, 16);
  return w;
}

int64_t to_ns(const eprosima::fastrtps::rtps::Time_t& t) {
  return static_cast<int64_t>(t.seconds()) * 1'000'000'000 + static_cast<int64_t>(t.nanosec());
}

// The largest UDP receive buffer the profile's transports ask for [bytes], 0 if none.
uint32_t requested_udp_receive_buffer(const fdds::DomainParticipantQos& qos) {
  uint32_t bytes = 0;
  for (const auto& t : qos.transport().user_transports) {
    if (const auto* udp = dynamic_cast<const eprosima::fastdds::rtps::UDPTransportDescriptor*>(t.get())) {
      bytes = std::max(bytes, udp->receiveBufferSize);
    }
  }
  return bytes;
}

}  // namespace

uint64_t kernel_receive_buffer_max() {
  std::ifstream f("/proc/sys/net/core/rmem_max");
  uint64_t bytes = 0;
  return f >> bytes ? bytes : 0;
}

std::string udp_receive_buffer_shortfall(const std::string& profiles, uint64_t requested, uint64_t rmem_max) {
  if (requested == 0 || rmem_max == 0 || rmem_max >= requested) return {};
  return profiles + " asks for a " + std::to_string(requested) + " B UDP receive buffer but net.core.rmem_max is " +
         std::to_string(rmem_max) + " B, so the kernel grants less: best-effort samples arriving while this process " +
         "is descheduled are dropped sooner. Raise it with: sudo sysctl -w net.core.rmem_max=" +
         std::to_string(requested) + " (persist it in /etc/sysctl.d/, docs/recording.md)";
}

// ---------------------------------------------------------------- Participant

Participant::Participant(const SystemConfig& sys, const std::string& name) : domain_id_(sys.domain_id) {
  register_type_objects();
  load_profiles(sys.dds_profiles);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(sys.participant_profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError(sys.dds_profiles + ": no participant profile '" + sys.participant_profile + "'");
  }
  qos.name(name);
  // Security first: a missing certificate is a configuration error before any DDS activity.
  const std::string identity = security::resolve_identity(sys.security, name);
  if (sys.security.enabled) {
    security::apply(qos, sys.security, identity);
    spdlog::info(
        "DDS security on: participant '{}' runs as identity '{}' ({}): authenticated, access-controlled, encrypted",
        name, identity, sys.security.dir);
  } else {
    spdlog::info("DDS security off: participant '{}' is unauthenticated and unencrypted (security.enabled in {})", name,
                 sys.file);
  }
  receive_buffer_shortfall_ =
      udp_receive_buffer_shortfall(sys.dds_profiles, requested_udp_receive_buffer(qos), kernel_receive_buffer_max());
  // The listener only hears participant discovery (StatusMask none: no data or status events
  // are routed to it).
  // Never the id of a crashed participant whose shared-memory ports peers may still push into
  // (talus/participant_id.hpp). Two processes starting together may pick the same id: Fast DDS
  // then moves the second to the next free ports itself (its port mutation).
  if (qos.wire_protocol().participant_id < 0) {
    const auto& pp = qos.wire_protocol().port;
    const RtpsPortMapping ports{pp.portBase, pp.domainIDGain, pp.participantIDGain, pp.offsetd1, pp.offsetd3};
    qos.wire_protocol().participant_id =
        unclaimed_participant_id(sys.domain_id, ports, [](uint32_t port) { return shm_port_claimed(port); });
  }
  participant_ = factory->create_participant(sys.domain_id, qos, &peers_, fdds::StatusMask::none());
  if (!participant_) {
    throw DdsError("cannot create a DDS participant on domain " + std::to_string(sys.domain_id) +
                   (sys.security.enabled ? " with DDS security as '" + identity +
                                               "' (see the Fast DDS SECURITY error above; ./talus security check " +
                                               sys.security.dir + ")"
                                         : ""));
  }
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) throw DdsError("cannot create DDS publisher/subscriber");
}

Participant::~Participant() {
  if (!participant_) return;
  // Endpoints are owned by their Writer/Reader objects, which must be gone by now.
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

void Participant::PeerListener::on_participant_discovery(fdds::DomainParticipant*,
                                                         eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) {
  using Info = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
  std::array<uint8_t, 12> key{};
  std::memcpy(key.data(), info.info.m_guid.guidPrefix.value, 12);
  std::lock_guard<std::mutex> lock(m_);
  if (info.status == Info::REMOVED_PARTICIPANT || info.status == Info::DROPPED_PARTICIPANT) {
    peers_.erase(key);
    return;
  }
  PeerInfo p;
  p.name = info.info.m_participantName.to_string();
  auto add = [&](const eprosima::fastrtps::rtps::Locator_t& l) {
    if (l.kind == LOCATOR_KIND_SHM) p.shared_memory = true;
    if (l.kind != LOCATOR_KIND_UDPv4) return;
    const uint32_t a = (uint32_t{l.address[12]} << 24) | (uint32_t{l.address[13]} << 16) |
                       (uint32_t{l.address[14]} << 8) | uint32_t{l.address[15]};
    if (std::find(p.ipv4.begin(), p.ipv4.end(), a) == p.ipv4.end()) p.ipv4.push_back(a);
  };
  for (const auto& l : info.info.metatraffic_locators.unicast) add(l);
  for (const auto& l : info.info.default_locators.unicast) add(l);
  peers_[key] = std::move(p);
}

// Under DDS Security: a participant that failed authentication or whose permissions did not
// verify. Logged once per participant (Fast DDS retries the handshake).
void Participant::PeerListener::onParticipantAuthentication(
    fdds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) {
  using Info = eprosima::fastrtps::rtps::ParticipantAuthenticationInfo;
  std::array<uint8_t, 12> key{};
  std::memcpy(key.data(), info.guid.guidPrefix.value, 12);
  std::lock_guard<std::mutex> lock(m_);
  if (info.status == Info::AUTHORIZED_PARTICIPANT) {
    refused_.erase(key);
    return;
  }
  if (!refused_.insert(key).second) return;
  std::string guid;
  for (const uint8_t b : key) guid += fmt::format("{:02x}", b);
  spdlog::warn(
      "DDS security: refused participant {} (authentication or permissions failed; it can neither read nor write here)",
      guid);
}

bool Participant::PeerListener::find(const WriterId& w, PeerInfo& out) const {
  std::array<uint8_t, 12> key{};
  std::memcpy(key.data(), w.bytes.data(), 12);
  std::lock_guard<std::mutex> lock(m_);
  const auto it = peers_.find(key);
  if (it == peers_.end()) return false;
  out = it->second;
  return true;
}

bool Participant::peer_of(const WriterId& writer, PeerInfo& out) const {
  // This process's own writers (the launcher's or a tool's requests and the supervisor in one
  // process: tests) are not "discovered": they are this host.
  const auto* g = participant_->guid().guidPrefix.value;
  if (std::memcmp(g, writer.bytes.data(), 12) == 0) {
    out.name = "(this process)";
    out.ipv4 = {0x7f000001u};
    return true;
  }
  return peers_.find(writer, out);
}

void Participant::register_type_support(fdds::TypeSupport ts) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string& name = ts.get_type_name();
  if (types_.count(name)) return;
  // No XTypes TypeInformation (PID 0x75) in discovery: Fast DDS 2.9 serializes it in a form
  // other vendors reject (Cyclone DDS 0.10 drops every Talus endpoint as "invalid qos/parameters"
  // and never matches). No legacy TypeObject either: a Fast DDS 2.9 participant with a listener
  // that discovers a TypeObject holding a sequence of structs (SafetyStatus.active_trips)
  // segfaults in TypeObjectFactory::is_type_identifier_complete (eProsima/Fast-DDS#3296; seen
  // here in tests/interop). Tools get the types from idl/ or from the IDL text every recording
  // embeds.
  ts->auto_fill_type_information(false);
  ts->auto_fill_type_object(false);
  if (ts.register_type(participant_) != ReturnCode_t::RETCODE_OK) throw DdsError("cannot register type " + name);
  types_.insert(name);
}

fdds::Topic* Participant::topic(const std::string& name, const std::string& type) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (auto it = topics_.find(name); it != topics_.end()) return it->second;
  fdds::Topic* t = participant_->create_topic(name, type, fdds::TOPIC_QOS_DEFAULT);
  if (!t) throw DdsError("cannot create topic " + name + " of type " + type);
  topics_[name] = t;
  return t;
}

// ---------------------------------------------------------------- Writer

WriterBase::WriterBase(Participant& p, const std::string& topic, const std::string& type, QosClass qos)
    : participant_(p), topic_name_(topic) {
  const std::string profile = std::string(qos_class_name(qos)) + ".writer";
  writer_ = p.publisher()->create_datawriter_with_profile(p.topic(topic, type), profile, this, fdds::StatusMask::all());
  if (!writer_) throw DdsError("cannot create a writer for " + topic + " with profile '" + profile + "'");
}

WriterBase::~WriterBase() {
  if (writer_) participant_.publisher()->delete_datawriter(writer_);
}

bool WriterBase::write_raw(void* data) {
  if (writer_->write(data)) return true;
  // Rate-limited: a failing 1 kHz writer must not flood the log.
  if ((write_failures_++ % 1000) == 0)
    spdlog::warn("write on {} failed ({} so far)", topic_name_, write_failures_.load());
  return false;
}

WriterId WriterBase::id() const { return to_writer_id(writer_->guid()); }

void WriterBase::on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) {
  status_.matched = s.current_count;
}
void WriterBase::on_offered_deadline_missed(fdds::DataWriter*, const fdds::OfferedDeadlineMissedStatus& s) {
  status_.deadline_missed = static_cast<uint64_t>(s.total_count);
}
void WriterBase::on_offered_incompatible_qos(fdds::DataWriter*, const fdds::OfferedIncompatibleQosStatus& s) {
  status_.incompatible_qos = static_cast<uint64_t>(s.total_count);
  spdlog::error("{}: a reader requested QoS this writer cannot offer (policy id {})", topic_name_, s.last_policy_id);
}

// ---------------------------------------------------------------- Reader

ReaderBase::ReaderBase(Participant& p, const std::string& topic, const std::string& type, QosClass qos, ReaderRole role)
    : participant_(p), topic_name_(topic) {
  const std::string profile = std::string(qos_class_name(qos)) + (role == ReaderRole::Record ? ".record" : ".reader");
  // Data availability goes through the WaitSet, everything else through the listener.
  fdds::StatusMask mask = fdds::StatusMask::all();
  mask >> fdds::StatusMask::data_available();
  mask >> fdds::StatusMask::data_on_readers();
  reader_ = p.subscriber()->create_datareader_with_profile(p.topic(topic, type), profile, this, mask);
  if (!reader_) throw DdsError("cannot create a reader for " + topic + " with profile '" + profile + "'");
  reader_->get_statuscondition().set_enabled_statuses(fdds::StatusMask::data_available());
  waitset_.attach_condition(reader_->get_statuscondition());
  active_.reserve(4);  // one condition is attached
}

ReaderBase::~ReaderBase() {
  if (reader_) {
    waitset_.detach_condition(reader_->get_statuscondition());
    participant_.subscriber()->delete_datareader(reader_);
  }
}

// Only the WaitSet: DATA_AVAILABLE stays raised until the next take, so data that arrived
// before the call returns at once. Not DataReader::get_unread_count(): in Fast DDS 2.9.1 its
// counter goes out of step on a KEEP_LAST reader fed by two writers, and Debian's build asserts
// on it (a second controller started by mistake aborted talus-bridge). Every caller drains
// with take() afterwards, so an early or spurious wake-up costs one empty take.
bool ReaderBase::wait(std::chrono::nanoseconds timeout) {
  fdds::ConditionSeq& active = active_;
  const auto secs = std::chrono::duration_cast<std::chrono::seconds>(timeout);
  const eprosima::fastrtps::Duration_t d(static_cast<int32_t>(secs.count()),
                                         static_cast<uint32_t>((timeout - secs).count()));
  waitset_.wait(active, d);
  return !active.empty();
}

bool ReaderBase::take_raw(void* data, SampleMeta* meta) {
  fdds::SampleInfo info;
  while (reader_->take_next_sample(data, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    if (meta) {
      meta->source_time_ns = to_ns(info.source_timestamp);
      meta->reception_time_ns = to_ns(info.reception_timestamp);
      meta->writer_sequence = info.sample_identity.sequence_number().to64long();
      meta->writer = to_writer_id(info.sample_identity.writer_guid());
    }
    return true;
  }
  return false;
}

void ReaderBase::on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) {
  {
    std::lock_guard<std::mutex> lock(matched_mutex_);
    const WriterId w = to_writer_id(s.last_publication_handle);
    if (s.current_count_change > 0) matched_.add(w);
    if (s.current_count_change < 0) matched_.remove(w);
  }
  status_.matched = s.current_count;
}

MatchedWriters ReaderBase::matched_writers() const {
  std::lock_guard<std::mutex> lock(matched_mutex_);
  return matched_;
}
void ReaderBase::on_requested_deadline_missed(fdds::DataReader*, const fdds::RequestedDeadlineMissedStatus& s) {
  status_.deadline_missed = static_cast<uint64_t>(s.total_count);
}
void ReaderBase::on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& s) {
  status_.alive_writers = s.alive_count;
  if (s.not_alive_count_change > 0) status_.liveliness_lost += static_cast<uint64_t>(s.not_alive_count_change);
}
void ReaderBase::on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& s) {
  status_.samples_lost = static_cast<uint64_t>(s.total_count);
}
void ReaderBase::on_requested_incompatible_qos(fdds::DataReader*, const fdds::RequestedIncompatibleQosStatus& s) {
  status_.incompatible_qos = static_cast<uint64_t>(s.total_count);
  spdlog::error("{}: a writer offers QoS incompatible with this reader (policy id {})", topic_name_, s.last_policy_id);
}

}  // namespace talus::bus
