// The authenticated agent link's cost per packet (firmware/protocol/agent_inbox.hpp): encode
// and sign (BM_AgentPacketSend), and authenticate, check and decode in a receiving inbox
// (BM_AgentPacketReceive: tag, sender, receiver, session, freshness, replay window,
// plausibility), for the smallest-but-one and the largest message type, with the firmware's
// portable BLAKE2b (mac:0, what the Cortex-M images run) and libsodium's (mac:1, the hosts').
// BM_AgentPacketDecodeOnly: the decoder with a tag that fails (the cost of a forgery).
// Command: build/host-release/tests/antsm_bench_agent_link --benchmark_min_time=0.5
#include "firmware/protocol/agent_inbox.hpp"
#include "firmware/protocol/agent_messages.hpp"
#include "hal/sodium/sodium_mac.hpp"

#include <benchmark/benchmark.h>

#include <array>
#include <cstdint>

namespace {

using namespace antsm;
using namespace antsm::protocol;

LinkAuth auth_of(std::int64_t mac) {
  LinkKey key{};
  key.fill(0x42);
  return mac == 0 ? LinkAuth{key, &portable_mac, true} : hal::sodium::link_auth(key);
}

template <typename M>
M sample();
template <>
StateMessage sample<StateMessage>() {
  StateMessage m;
  m.state.pose << 0.1, 0.2, 0.3, 1.0, 0.0, 0.0, 0.0;
  return m;
}
template <>
SmmsForwardMessage sample<SmmsForwardMessage>() {
  SmmsForwardMessage m;
  m.target_valid = true;
  return m;
}

template <typename M>
void BM_AgentPacketSend(benchmark::State& state) {
  (void)hal::sodium::initialise();
  const OutLink link{2, auth_of(state.range(0))};
  AgentOutbox out(1);
  const M m = sample<M>();
  std::array<std::uint8_t, kAgentPacketMaxBytes> bytes{};
  TimeNs now = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(out.encode(now, m, link, bytes));
    benchmark::ClobberMemory();
    now += 1'000'000;
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(kPacketBytes<M>));
}

// Packets signed in advance (a window's worth, with increasing numbers), then received.
template <typename M>
void BM_AgentPacketReceive(benchmark::State& state) {
  (void)hal::sodium::initialise();
  const LinkAuth a = auth_of(state.range(0));
  constexpr std::size_t kPackets = 1024;
  static std::array<std::array<std::uint8_t, kAgentPacketMaxBytes>, kPackets> wire{};
  AgentOutbox out(1);
  for (std::size_t k = 0; k < kPackets; ++k) {
    out.encode(static_cast<TimeNs>(k) * 1'000'000, sample<M>(), OutLink{2, a}, wire[k]);
  }
  InboxPolicy p;
  p.auth = a;
  p.receiver = 2;
  AgentInbox<M> inbox(1, p);
  std::size_t k = 0;
  std::uint32_t epoch = 1;
  for (auto _ : state) {
    if (k == kPackets) {  // start over as a restarted sender: a new epoch, the same bytes
      state.PauseTiming();
      k = 0;
      ++epoch;
      out.resume_at(epoch, 0);
      for (std::size_t j = 0; j < kPackets; ++j) {
        out.encode(static_cast<TimeNs>(j) * 1'000'000, sample<M>(), OutLink{2, a}, wire[j]);
      }
      inbox = AgentInbox<M>(1, p);
      state.ResumeTiming();
    }
    const TimeNs now = static_cast<TimeNs>(k) * 1'000'000 + 500'000;
    benchmark::DoNotOptimize(
        inbox.accept(std::span<const std::uint8_t>(wire[k].data(), kPacketBytes<M>), now));
    ++k;
  }
  if (inbox.counters().rejected > 0) {
    state.SkipWithError("a packet was rejected");
  }
}

template <typename M>
void BM_AgentPacketDecodeOnly(benchmark::State& state) {
  (void)hal::sodium::initialise();
  const LinkAuth a = auth_of(state.range(0));
  std::array<std::uint8_t, kAgentPacketMaxBytes> bytes{};
  AgentOutbox out(1);
  out.encode(0, sample<M>(), OutLink{2, a}, bytes);
  bytes[30] ^= 1U;  // forged
  AgentHeader h;
  M m{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(decode_agent_message(
        std::span<const std::uint8_t>(bytes.data(), kPacketBytes<M>), a, h, m));
  }
}

BENCHMARK(BM_AgentPacketSend<StateMessage>)->ArgName("mac")->Arg(0)->Arg(1);
BENCHMARK(BM_AgentPacketSend<SmmsForwardMessage>)->ArgName("mac")->Arg(0)->Arg(1);
BENCHMARK(BM_AgentPacketReceive<StateMessage>)->ArgName("mac")->Arg(0)->Arg(1);
BENCHMARK(BM_AgentPacketReceive<SmmsForwardMessage>)->ArgName("mac")->Arg(0)->Arg(1);
BENCHMARK(BM_AgentPacketDecodeOnly<StateMessage>)->ArgName("mac")->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
