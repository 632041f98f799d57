#include "librarian/bridge/lcm_link.h"

#include <poll.h>

#include <algorithm>

#include "librarian/common/error.h"
#include "librarian/hal/status.h"

namespace librarian::bridge {

LcmLink::LcmLink(const std::string& provider, const std::string& channel_prefix)
    : provider_(provider), prefix_(channel_prefix) {
  const bool plain = std::all_of(prefix_.begin(), prefix_.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
  if (!plain) throw InputError("LCM channel prefix '" + prefix_ + "': letters, digits and '_' only");
  lcm_ = std::make_unique<lcm::LCM>(provider_);
  if (!lcm_->good()) throw hal::SetupError("LCM cannot open the provider '" + provider_ + "'");
}

LcmLink::~LcmLink() = default;

std::string LcmLink::channel_name(const messages::Channel& channel) const {
  return prefix_ + std::string(channel.name);
}

void LcmLink::add_subscriber(const messages::Channel& channel, Take take) {
  auto subscriber = std::make_unique<Subscriber>();
  subscriber->take = std::move(take);
  lcm_->subscribe(channel_name(channel), &Subscriber::on, subscriber.get());
  subscribers_.push_back(std::move(subscriber));
}

bool LcmLink::take_sequence(ChannelCounts& counts, std::int64_t sequence) {
  if (counts.last_sequence && sequence <= *counts.last_sequence) {
    if (*counts.last_sequence - sequence < kRestartGap) {
      ++counts.out_of_order;
      return false;
    }
    ++counts.restarts;
  }
  counts.last_sequence = sequence;
  return true;
}

bool LcmLink::publish_bytes(const messages::Channel& channel, std::span<const std::uint8_t> bytes) {
  return lcm_->publish(channel_name(channel), bytes.data(), static_cast<unsigned>(bytes.size())) == 0;
}

bool LcmLink::handle(std::chrono::milliseconds timeout) {
  // the first wait may block up to the timeout; then whatever else is waiting, without blocking
  const int waited = lcm_->handleTimeout(static_cast<int>(std::max<std::int64_t>(timeout.count(), 0)));
  if (waited <= 0) return waited == 0;
  for (pollfd ready{lcm_->getFileno(), POLLIN, 0}; ::poll(&ready, 1, 0) > 0; ready.revents = 0) {
    if (lcm_->handle() < 0) return false;
  }
  return true;
}

ChannelCounts LcmLink::counts(const messages::Channel& channel) const {
  const auto it = counts_.find(std::string(channel.name));
  return it == counts_.end() ? ChannelCounts{} : it->second;
}

ChannelCounts LcmLink::totals() const {
  ChannelCounts total;
  for (const auto& [name, c] : counts_) {
    total.accepted += c.accepted;
    total.malformed += c.malformed;
    total.out_of_order += c.out_of_order;
    total.restarts += c.restarts;
  }
  return total;
}

}  // namespace librarian::bridge
