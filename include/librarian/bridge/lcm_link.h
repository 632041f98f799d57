#pragma once
/// @file
/// One end of the LCM link between the robot's processes (or the twin) and a client: typed
/// publish and subscribe over messages::decode, which never trusts the bytes, with every
/// dropped datagram counted by why.

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "librarian/messages/channels.h"
#include "librarian/messages/lcm_codec.h"

namespace librarian::bridge {

/// What one channel received: taken, and dropped by why.
struct ChannelCounts {
  std::int64_t accepted = 0;
  std::int64_t malformed = 0;     ///< not exactly one message of the type (messages::DecodeError)
  std::int64_t out_of_order = 0;  ///< a sequence not after the last one taken: stale or repeated
  std::int64_t restarts = 0;      ///< a sequence far behind: the publisher started again, taken
  std::optional<std::int64_t> last_sequence;
};

/// An LCM instance and its subscriptions. Handlers run inside handle(), on its caller's
/// thread. Not thread-safe: a link shared between threads is used under one lock (the
/// `lcm` backend's receiving thread polls file_descriptor() without it).
class LcmLink {
 public:
  /// A publisher whose sequence falls this far behind the last one taken has restarted: its
  /// message is taken again (and counted in restarts) instead of dropped for ever.
  static constexpr std::int64_t kRestartGap = 1000;

  /// Opens `provider` (an LCM URL; messages::kLoopbackProvider on one machine). Every channel
  /// is `channel_prefix` + its name: letters, digits and '_' only, so that two robots (or two
  /// tests) share a network apart. @throws hal::SetupError when LCM cannot open the provider,
  /// InputError for a bad prefix.
  LcmLink(const std::string& provider, const std::string& channel_prefix = "");
  ~LcmLink();
  LcmLink(const LcmLink&) = delete;
  LcmLink& operator=(const LcmLink&) = delete;

  /// Calls `on_message` with each datagram on `channel` that decodes as a `Message` and, when
  /// `ordered`, whose sequence comes after the last one taken. The rest are counted.
  template <typename Message>
  void subscribe(const messages::Channel& channel, std::function<void(const Message&)> on_message,
                 bool ordered = true) {
    ChannelCounts* counts = &counts_[std::string(channel.name)];
    add_subscriber(channel, [on_message = std::move(on_message), ordered, counts](std::span<const std::uint8_t> bytes) {
      Message message;
      if (messages::decode(bytes, message)) {
        ++counts->malformed;
        return;
      }
      if (ordered && !take_sequence(*counts, message.sequence)) return;
      ++counts->accepted;
      on_message(message);
    });
  }

  /// Publishes `message` on `channel` with the next sequence number of this link's channel
  /// (written into `message`). false when LCM refused it.
  template <typename Message>
  bool publish(const messages::Channel& channel, Message& message) {
    message.sequence = ++sent_[std::string(channel.name)];
    const std::vector<std::uint8_t> bytes = messages::encode(message);
    return publish_bytes(channel, bytes);
  }
  /// Publishes raw bytes as they are (a test's malformed datagram).
  bool publish_bytes(const messages::Channel& channel, std::span<const std::uint8_t> bytes);

  /// Handles what arrives within `timeout` (zero: only what is waiting), every datagram
  /// waiting. false on an LCM error.
  bool handle(std::chrono::milliseconds timeout);

  /// What `channel` received so far.
  ChannelCounts counts(const messages::Channel& channel) const;
  /// The sum over every channel subscribed.
  ChannelCounts totals() const;
  const std::string& provider() const { return provider_; }
  /// The socket LCM receives on, to wait for datagrams with poll() outside handle().
  int file_descriptor() const { return lcm_->getFileno(); }
  std::string channel_name(const messages::Channel& channel) const;

 private:
  using Take = std::function<void(std::span<const std::uint8_t>)>;
  struct Subscriber {
    Take take;
    void on(const lcm::ReceiveBuffer* buffer, const std::string&) {
      take({static_cast<const std::uint8_t*>(buffer->data), buffer->data_size});
    }
  };
  // whether `sequence` is taken after the counts' last; counts the drop when not
  static bool take_sequence(ChannelCounts& counts, std::int64_t sequence);
  void add_subscriber(const messages::Channel& channel, Take take);

  std::string provider_;
  std::string prefix_;
  std::unique_ptr<lcm::LCM> lcm_;
  std::vector<std::unique_ptr<Subscriber>> subscribers_;
  std::map<std::string, ChannelCounts> counts_;
  std::map<std::string, std::int64_t> sent_;
};

}  // namespace librarian::bridge
