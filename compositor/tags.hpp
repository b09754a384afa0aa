#pragma once
// The MPI tags of the compositor's messages, in one place. The compositor sends them on its
// communicator's isolated() duplicate, so no other module's message can match them; the values
// only keep the compositor's own exchanges apart.
namespace cl::compositor::tags {

inline constexpr int kGather = 4101;        // rows to the root (gatherRows)
inline constexpr int kRoundBase = 5200;     // a strategy's round r: kRoundBase + 2r and + 2r + 1
inline constexpr int kHalo = 5300;          // rows fetched from their owners (fetchRows)
inline constexpr int kRedistribute = 5400;  // interleaved blocks to their regions
inline constexpr int kRehearsal = 5500;     // bands' rectangles while `auto` plans (bounds_cost)

}  // namespace cl::compositor::tags
