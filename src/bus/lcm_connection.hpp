#pragma once
// Opening the bus with an error a person can act on. lcm::LCM only reports "not good"; the
// usual causes here are a missing multicast route or a malformed URL.

#include <lcm/lcm-cpp.hpp>

#include <memory>
#include <string>

namespace forearm::bus {

// LCM's own default, spelled out so that --help can show it.
inline constexpr const char* kDefaultLcmUrl = "udpm://239.255.76.67:7667?ttl=0";

// The receive buffer every forearm node asks for on udpm:// (2 MiB). The kernel's default
// (about 200 KiB) holds some 25 ms of a 1 kHz session's traffic, since every subscriber socket
// receives every channel; a node that is descheduled for longer on a busy 2-core machine would
// drop samples. The kernel caps it at net.core.rmem_max.
inline constexpr int kReceiveBufferBytes = 2 * 1024 * 1024;

// `url` with recv_buf_size=kReceiveBufferBytes added when it is a udpm:// URL that sets none.
std::string with_receive_buffer(const std::string& url);

// LCM keeps at most 30 messages queued per subscription and silently drops the rest: 30 ms of a
// 1 kHz stream. Every forearm subscription gets room for 10 s instead.
inline constexpr int kSubscriptionQueueCapacity = 10000;

// lcm.subscribe() with kSubscriptionQueueCapacity; use it for every subscription.
template <class Message, class Handler>
lcm::Subscription* subscribe(lcm::LCM& lcm, const std::string& channel,
                             void (Handler::*method)(const lcm::ReceiveBuffer*, const std::string&,
                                                     const Message*),
                             Handler* handler) {
  lcm::Subscription* subscription = lcm.subscribe(channel, method, handler);
  if (subscription) subscription->setQueueCapacity(kSubscriptionQueueCapacity);
  return subscription;
}

// The same for an undecoded subscription (a channel regex, for recording).
template <class Handler>
lcm::Subscription* subscribe_raw(lcm::LCM& lcm, const std::string& channel_regex,
                                 void (Handler::*method)(const lcm::ReceiveBuffer*,
                                                         const std::string&),
                                 Handler* handler) {
  lcm::Subscription* subscription = lcm.subscribe(channel_regex, method, handler);
  if (subscription) subscription->setQueueCapacity(kSubscriptionQueueCapacity);
  return subscription;
}

// Returns a connected lcm::LCM (with_receive_buffer applied) or throws std::runtime_error
// naming the URL and what to try.
std::unique_ptr<lcm::LCM> open_lcm(const std::string& url);

}  // namespace forearm::bus
