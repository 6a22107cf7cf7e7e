#pragma once
// Typed publish/subscribe over Fast DDS, with QoS taken only from the XML profiles
// (config/fastdds_profiles.xml) by topic class. One Participant per process.
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "talus/msg.hpp"
#include "talus/system_config.hpp"
#include "talus/topics.hpp"
#include "talus/writer_id.hpp"

namespace talus::bus {

namespace fdds = eprosima::fastdds::dds;

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Which reader profile to use: the control profile (newest sample, deadline) or the
// recorder profile (deep history, no deadline).
enum class ReaderRole { Control, Record };

// Counters the listeners keep, readable from any thread.
struct EndpointStatus {
  std::atomic<int32_t> matched{0};
  std::atomic<uint64_t> deadline_missed{0};
  std::atomic<int32_t> alive_writers{0};     // readers: writers whose liveliness holds
  std::atomic<uint64_t> liveliness_lost{0};  // readers: alive->not-alive transitions seen
  std::atomic<uint64_t> samples_lost{0};
  std::atomic<uint64_t> incompatible_qos{0};
};

struct SampleMeta {
  int64_t source_time_ns = 0;     // writer's CLOCK_REALTIME stamp
  int64_t reception_time_ns = 0;  // local CLOCK_REALTIME at reception
  uint64_t writer_sequence = 0;   // RTPS sequence number of the sample
  WriterId writer;                // RTPS GUID of the writer that sent it
};

class Participant;

// Another participant as discovery announced it (its own claim, see talus/origin.hpp).
struct PeerInfo {
  std::string name;
  std::vector<uint32_t> ipv4;  // announced unicast IPv4 addresses (metatraffic and user), host order
  bool shared_memory = false;  // announces a shared-memory locator (a process on this host)
};

// net.core.rmem_max [bytes]: Linux caps every socket's receive buffer at it; 0 if unreadable.
uint64_t kernel_receive_buffer_max();
// Empty when `rmem_max` grants the `requested` UDP receive buffer of the profiles file
// `profiles` (or either is unknown, 0); otherwise a warning naming the sysctl to raise.
std::string udp_receive_buffer_shortfall(const std::string& profiles, uint64_t requested, uint64_t rmem_max);

class WriterBase : public fdds::DataWriterListener {
 public:
  ~WriterBase() override;
  const EndpointStatus& status() const { return status_; }
  const std::string& topic_name() const { return topic_name_; }
  fdds::DataWriter* native() { return writer_; }
  // This writer's RTPS GUID (what readers see in SampleMeta::writer).
  WriterId id() const;

 protected:
  WriterBase(Participant& p, const std::string& topic, const std::string& type, QosClass qos);
  bool write_raw(void* data);

 private:
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override;
  void on_offered_deadline_missed(fdds::DataWriter*, const fdds::OfferedDeadlineMissedStatus& s) override;
  void on_offered_incompatible_qos(fdds::DataWriter*, const fdds::OfferedIncompatibleQosStatus& s) override;

  Participant& participant_;
  std::string topic_name_;
  fdds::DataWriter* writer_ = nullptr;
  EndpointStatus status_;
  std::atomic<uint64_t> write_failures_{0};
};

template <typename T>
class Writer : public WriterBase {
 public:
  Writer(Participant& p, const Topic<T>& t);
  bool write(const T& sample) { return write_raw(const_cast<T*>(&sample)); }
};

class ReaderBase : public fdds::DataReaderListener {
 public:
  ~ReaderBase() override;
  const EndpointStatus& status() const { return status_; }
  const std::string& topic_name() const { return topic_name_; }
  // Blocks until data arrives or `timeout` passes; true if it did (drain with take(): a wake-up
  // can find nothing left).
  bool wait(std::chrono::nanoseconds timeout);
  fdds::DataReader* native() { return reader_; }
  // The writers matched right now, kept from the match callbacks (Fast DDS 2.9 does not
  // implement get_matched_publications). Cheap: a copy under an uncontended mutex.
  MatchedWriters matched_writers() const;

 protected:
  ReaderBase(Participant& p, const std::string& topic, const std::string& type, QosClass qos, ReaderRole role);
  bool take_raw(void* data, SampleMeta* meta);

 private:
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) override;
  void on_requested_deadline_missed(fdds::DataReader*, const fdds::RequestedDeadlineMissedStatus& s) override;
  void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& s) override;
  void on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& s) override;
  void on_requested_incompatible_qos(fdds::DataReader*, const fdds::RequestedIncompatibleQosStatus& s) override;

  Participant& participant_;
  std::string topic_name_;
  fdds::DataReader* reader_ = nullptr;
  fdds::WaitSet waitset_;
  fdds::ConditionSeq active_;  // wait()'s result, reused: no allocation per call
  EndpointStatus status_;
  mutable std::mutex matched_mutex_;
  MatchedWriters matched_;
};

template <typename T>
class Reader : public ReaderBase {
 public:
  Reader(Participant& p, const Topic<T>& t, ReaderRole role = ReaderRole::Control);
  // Takes the next valid sample (skipping disposal/unregister notices). False if none.
  bool take(T& out, SampleMeta* meta = nullptr) { return take_raw(&out, meta); }
};

class Participant {
 public:
  // Loads the XML profiles named in `sys` and creates the participant from its profile on
  // sys.domain_id. `name` shows up in discovery (e.g. "talus-bridge").
  Participant(const SystemConfig& sys, const std::string& name);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  template <typename T>
  std::unique_ptr<Writer<T>> writer(const Topic<T>& t) {
    return std::make_unique<Writer<T>>(*this, t);
  }
  template <typename T>
  std::unique_ptr<Reader<T>> reader(const Topic<T>& t, ReaderRole role = ReaderRole::Control) {
    return std::make_unique<Reader<T>>(*this, t, role);
  }

  int domain_id() const { return domain_id_; }
  fdds::DomainParticipant* native() { return participant_; }

  // Empty when the kernel grants the UDP receive buffer the profile asks for; otherwise why
  // not (Linux silently caps SO_RCVBUF at net.core.rmem_max) and what that costs: a
  // best-effort subscriber descheduled for longer than the buffer holds loses samples.
  const std::string& receive_buffer_shortfall() const { return receive_buffer_shortfall_; }

  // The participant `writer` belongs to, as discovered; false if it is not (or no longer) known.
  bool peer_of(const WriterId& writer, PeerInfo& out) const;

  // Registers a type (once per name). Every type of every Talus process goes through here,
  // also raw byte types (recorder, replay), so that none announces XTypes TypeInformation
  // (see bus.cpp: other vendors reject Fast DDS 2.9's encoding of it).
  void register_type_support(fdds::TypeSupport ts);
  template <typename T>
  void register_type() {
    register_type_support(fdds::TypeSupport(new typename TypeSupportOf<T>::type()));
  }
  fdds::Topic* topic(const std::string& name, const std::string& type);
  fdds::Publisher* publisher() { return publisher_; }
  fdds::Subscriber* subscriber() { return subscriber_; }

 private:
  class PeerListener : public fdds::DomainParticipantListener {
   public:
    void on_participant_discovery(fdds::DomainParticipant*,
                                  eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
    void onParticipantAuthentication(fdds::DomainParticipant*,
                                     eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override;
    bool find(const WriterId& w, PeerInfo& out) const;

   private:
    mutable std::mutex m_;
    std::set<std::array<uint8_t, 12>> refused_;
    std::map<std::array<uint8_t, 12>, PeerInfo> peers_;
  };

  PeerListener peers_;  // declared before participant_: outlives it
  int domain_id_;
  std::string receive_buffer_shortfall_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::set<std::string> types_;
  std::map<std::string, fdds::Topic*> topics_;
};

template <typename T>
std::string type_name_of() {
  typename TypeSupportOf<T>::type ts;
  return ts.getName();
}

template <typename T>
Writer<T>::Writer(Participant& p, const Topic<T>& t)
    : WriterBase((p.register_type<T>(), p), t.name, type_name_of<T>(), t.qos) {}

template <typename T>
Reader<T>::Reader(Participant& p, const Topic<T>& t, ReaderRole role)
    : ReaderBase((p.register_type<T>(), p), t.name, type_name_of<T>(), t.qos, role) {}

}  // namespace talus::bus
