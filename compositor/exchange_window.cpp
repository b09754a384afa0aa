#include "compositor/exchange_window.hpp"

#include <algorithm>
#include <deque>
#include <limits>
#include <numeric>

#include "compositor/fat_tree.hpp"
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
  FatTreeRoute links{};  // the links it crosses: its sender's uplink, its receiver's downlink, and
  int linkCount = 0;     // on a fat tree the switches' links between
};

// The flows on one link.
struct OnLink {
  std::vector<int> ids;
  void add(int id) { ids.push_back(id); }
  void remove(int id) {
    const auto it = std::find(ids.begin(), ids.end(), id);
    CL_CHECK(it != ids.end());
    *it = ids.back();
    ids.pop_back();
  }
};

struct Rank {
  int nextSend = 1, nextReceive = 1;  // the next step to post
  int sending = 0, receiving = 0;     // in flight
  double end = 0.0;
};

// The flows in flight by the time each would end at its current rate: a binary heap of flow ids
// that knows where each id is, so that a flow whose rate changes moves in place (one entry a flow,
// at most kWindow a rank).
class FlowHeap {
 public:
  bool empty() const { return heap_.empty(); }
  int top() const { return heap_.front(); }
  double topEnd() const { return end_[static_cast<std::size_t>(heap_.front())]; }
  // Puts `id` in at `end`, or moves it there.
  void set(int id, double end) {
    const auto i = static_cast<std::size_t>(id);
    if (i >= end_.size()) end_.resize(i + 1), at_.resize(i + 1, kOut);
    const double was = end_[i];
    end_[i] = end;
    if (at_[i] == kOut) {
      at_[i] = heap_.size();
      heap_.push_back(id);
      up(at_[i]);
    } else if (end < was) {
      up(at_[i]);
    } else {
      down(at_[i]);
    }
  }
  void pop() {
    const int id = heap_.front();
    at_[static_cast<std::size_t>(id)] = kOut;
    heap_.front() = heap_.back();
    heap_.pop_back();
    if (!heap_.empty()) at_[static_cast<std::size_t>(heap_.front())] = 0, down(0);
  }

 private:
  static constexpr std::size_t kOut = static_cast<std::size_t>(-1);
  std::vector<int> heap_;
  std::vector<double> end_;
  std::vector<std::size_t> at_;
  double key(std::size_t k) const { return end_[static_cast<std::size_t>(heap_[k])]; }
  void place(std::size_t k, int id) {
    heap_[k] = id;
    at_[static_cast<std::size_t>(id)] = k;
  }
  void up(std::size_t k) {
    const int id = heap_[k];
    const double e = end_[static_cast<std::size_t>(id)];
    while (k > 0 && key((k - 1) / 2) > e) {
      place(k, heap_[(k - 1) / 2]);
      k = (k - 1) / 2;
    }
    place(k, id);
  }
  void down(std::size_t k) {
    const int id = heap_[k];
    const double e = end_[static_cast<std::size_t>(id)];
    const std::size_t n = heap_.size();
    for (;;) {
      std::size_t c = 2 * k + 1;
      if (c >= n) break;
      if (c + 1 < n && key(c + 1) < key(c)) ++c;
      if (key(c) >= e) break;
      place(k, heap_[c]);
      k = c;
    }
    place(k, id);
  }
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
        ranks_(start.size()),
        onLink_(static_cast<std::size_t>(model.fatTree.empty() ? 2L * n_
                                                               : fatTreeLinks(model.fatTree, n_))),
        start_(start),
        opening_(start.size()) {
    std::iota(opening_.begin(), opening_.end(), 0);
    std::stable_sort(opening_.begin(), opening_.end(),
                     [&](int a, int b) { return start[a] < start[b]; });
  }

  std::vector<double> run() {
    constexpr double kNever = std::numeric_limits<double>::infinity();
    std::size_t opened = 0;
    for (;;) {
      // The next event: a message past its latency, a rank's windows opening, a flow's end (ties
      // in that order).
      const double delayed = delayed_.empty() ? kNever : delayed_.front().t;
      const double open = opened < opening_.size() ? start_[opening_[opened]] : kNever;
      const double flow = flows_heap_.empty() ? kNever : flows_heap_.topEnd();
      if (delayed == kNever && open == kNever && flow == kNever) break;
      if (delayed <= open && delayed <= flow) {
        const Delayed d = delayed_.front();
        delayed_.pop_front();
        if (d.flow)
          beginFlow(d, d.t);
        else
          complete(d.from, d.to, d.t);
      } else if (open <= flow) {
        post(opening_[opened++], open);
      } else {
        const int id = flows_heap_.top();
        flows_heap_.pop();
        const Flow& f = flows_[static_cast<std::size_t>(id)];
        for (int k = 0; k < f.linkCount; ++k) onLink_[f.links[k]].remove(id);
        free_.push_back(id);
        rerate(f, flow);
        complete(f.from, f.to, flow);
      }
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
  std::vector<OnLink> onLink_;
  std::vector<Flow> flows_;
  const std::vector<double>& start_;
  std::vector<int> opening_;  // the ranks by when their windows open
  std::vector<int> free_;
  FlowHeap flows_heap_;
  std::deque<Delayed> delayed_;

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
    if (model_.fatTree.empty()) {
      f.links[0] = d.from, f.links[1] = n_ + d.to, f.linkCount = 2;
    } else {
      f.linkCount = fatTreeRoute(model_.fatTree, n_, d.from, d.to, f.links);
    }
    for (int k = 0; k < f.linkCount; ++k) onLink_[f.links[k]].add(id);
    rerate(f, t);
  }

  // The flows on the links of `changed` (which has just begun or ended) at their new shares.
  void rerate(const Flow& changed, double t) {
    for (int k = 0; k < changed.linkCount; ++k)
      for (int id : onLink_[changed.links[k]].ids) rerateFlow(id, t);
  }

  void rerateFlow(int id, double t) {
    Flow& f = flows_[static_cast<std::size_t>(id)];
    double rate = f.cap;
    for (int k = 0; k < f.linkCount; ++k)
      rate = std::min(rate, link_ / static_cast<double>(onLink_[f.links[k]].ids.size()));
    if (rate == f.rate) return;
    f.left = std::max(f.left - f.rate * (t - f.since), 0.0);
    f.since = t;
    f.rate = rate;
    flows_heap_.set(id, t + f.left / rate);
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

double windowedExchangeSeconds(int ranks, double flows) {
  constexpr double kMessage = 70e-9, kFlow = 1.1e-6;
  return static_cast<double>(ranks) * std::max(ranks - 1, 0) * kMessage + flows * kFlow;
}

}  // namespace cl::compositor
