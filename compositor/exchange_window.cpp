#include "compositor/exchange_window.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <deque>
#include <limits>
#include <queue>

#include "compositor/transport.hpp"
#include "core/check.hpp"

namespace cl::compositor {

namespace {

constexpr int kWindow = static_cast<int>(Transport::kExchangeWindow);

struct Flow {
  double left = 0.0;   // bytes still to move
  double rate = 0.0;   // bytes a second since `since`
  double since = 0.0;  // seconds
  double cap = 0.0;    // its size's rate (CostModel::wireSeconds)
  int from = 0, to = 0;
  std::uint32_t version = 0;
};

// At most kWindow flows on a rank's link each way (its sends, its receives in flight).
struct Links {
  std::array<int, kWindow> ids{};
  int count = 0;
  void add(int id) { ids[static_cast<std::size_t>(count++)] = id; }
  void remove(int id) {
    const auto last = ids.begin() + count;
    const auto it = std::find(ids.begin(), last, id);
    CL_CHECK(it != last);
    *it = ids[static_cast<std::size_t>(--count)];
  }
};

struct Rank {
  int nextSend = 1, nextReceive = 1;  // the next step to post
  int sending = 0, receiving = 0;     // in flight
  double end = 0.0;
  Links up, down;
};

// A timed event: a rank's windows open (kOpen), or a flow may end (kFlowEnd, stale if the flow's
// version moved on). Ties go in the order they were made.
enum Kind : std::uint8_t { kOpen, kFlowEnd };
struct Timed {
  double t;
  std::uint64_t order;
  Kind kind;
  int id;
  std::uint32_t version;
  bool operator>(const Timed& o) const { return t != o.t ? t > o.t : order > o.order; }
};

// A message that both ends have posted, after the latency: its flow begins, or (bytes that take
// under an eighth of the latency) it is done. Made at the current time + α, so in time order.
struct Delayed {
  double t;
  int from, to;
  double bytes;
  bool flow;
};

class Exchange {
 public:
  Exchange(const std::vector<double>& start, const std::function<double(int, int)>& bytes,
           const CostModel& model)
      : n_(static_cast<int>(start.size())),
        bytes_(bytes),
        model_(model),
        link_(std::max(model.bandwidth, model.smallBandwidth)),
        ranks_(start.size()) {
    for (int r = 0; r < n_; ++r) timed_.push({start[r], order_++, kOpen, r, 0});
  }

  std::vector<double> run() {
    while (!timed_.empty() || !delayed_.empty()) {
      const bool fromDelayed =
          !delayed_.empty() && (timed_.empty() || delayed_.front().t <= timed_.top().t);
      if (fromDelayed) {
        const Delayed d = delayed_.front();
        delayed_.pop_front();
        if (d.flow)
          beginFlow(d, d.t);
        else
          complete(d.from, d.to, d.t);
        continue;
      }
      const Timed e = timed_.top();
      timed_.pop();
      if (e.kind == kOpen) {
        post(e.id, e.t);
        continue;
      }
      Flow& f = flows_[static_cast<std::size_t>(e.id)];
      if (f.version != e.version) continue;  // its rate changed since
      const int from = f.from, to = f.to;
      ranks_[from].up.remove(e.id);
      ranks_[to].down.remove(e.id);
      free_.push_back(e.id);
      f.version += 1;
      rerate(from, to, e.t);
      complete(from, to, e.t);
    }
    std::vector<double> end;
    for (const Rank& r : ranks_) end.push_back(r.end);
    return end;
  }

 private:
  int n_;
  const std::function<double(int, int)>& bytes_;
  const CostModel& model_;
  double link_;
  std::vector<Rank> ranks_;
  std::vector<Flow> flows_;
  std::vector<int> free_;
  std::priority_queue<Timed, std::vector<Timed>, std::greater<>> timed_;
  std::deque<Delayed> delayed_;
  std::uint64_t order_ = 0;

  // Rank r's windows refilled at time t; a message whose other end has posted it already moves.
  void post(int r, double t) {
    Rank& me = ranks_[r];
    for (; me.receiving < kWindow && me.nextReceive < n_; ++me.receiving, ++me.nextReceive) {
      const int s = me.nextReceive, from = (r - s + n_) % n_;
      if (ranks_[from].nextSend > s) begin(from, r, t);
    }
    for (; me.sending < kWindow && me.nextSend < n_; ++me.sending, ++me.nextSend) {
      const int s = me.nextSend, to = (r + s) % n_;
      if (ranks_[to].nextReceive > s) begin(r, to, t);
    }
  }

  void begin(int from, int to, double t) {
    const double b = bytes_(from, to);
    const bool flow = model_.wireSeconds(b) * 8.0 >= model_.latency && b > 0.0;
    delayed_.push_back({t + model_.latency, from, to, b, flow});
  }

  void beginFlow(const Delayed& d, double t) {
    int id = 0;
    if (free_.empty()) {
      id = static_cast<int>(flows_.size());
      flows_.emplace_back();
    } else {
      id = free_.back();
      free_.pop_back();
    }
    Flow& f = flows_[static_cast<std::size_t>(id)];
    f.left = d.bytes;
    f.rate = 0.0;
    f.since = t;
    f.cap = d.bytes / model_.wireSeconds(d.bytes);
    f.from = d.from;
    f.to = d.to;
    ranks_[d.from].up.add(id);
    ranks_[d.to].down.add(id);
    rerate(d.from, d.to, t);
  }

  // The flows on `from`'s uplink and `to`'s downlink at their new shares.
  void rerate(int from, int to, double t) {
    const Rank& a = ranks_[from];
    const Rank& b = ranks_[to];
    for (int k = 0; k < a.up.count; ++k) rerateFlow(a.up.ids[static_cast<std::size_t>(k)], t);
    for (int k = 0; k < b.down.count; ++k) {
      const int id = b.down.ids[static_cast<std::size_t>(k)];
      if (flows_[static_cast<std::size_t>(id)].from != from) rerateFlow(id, t);
    }
  }

  void rerateFlow(int id, double t) {
    Flow& f = flows_[static_cast<std::size_t>(id)];
    const double rate =
        std::min({f.cap, link_ / ranks_[f.from].up.count, link_ / ranks_[f.to].down.count});
    if (rate == f.rate) return;
    f.left = std::max(f.left - f.rate * (t - f.since), 0.0);
    f.since = t;
    f.rate = rate;
    f.version += 1;
    timed_.push({t + f.left / rate, order_++, kFlowEnd, id, f.version});
  }

  void complete(int from, int to, double t) {
    Rank& a = ranks_[from];
    Rank& b = ranks_[to];
    a.sending -= 1;
    b.receiving -= 1;
    a.end = std::max(a.end, t);
    b.end = std::max(b.end, t);
    post(from, t);
    post(to, t);
  }
};

}  // namespace

std::vector<double> windowedExchange(const std::vector<double>& start,
                                     const std::function<double(int, int)>& bytes,
                                     const CostModel& model) {
  CL_CHECK(model.bandwidth > 0.0);
  std::vector<double> end = Exchange(start, bytes, model).run();
  // A rank with no partner is done when its windows open.
  for (std::size_t r = 0; r < end.size(); ++r) end[r] = std::max(end[r], start[r]);
  return end;
}

double windowedExchangeMessages(int ranks) {
  return static_cast<double>(ranks) * std::max(ranks - 1, 0);
}

}  // namespace cl::compositor
