#include "node/render/channels.hpp"

namespace cl {

const std::vector<std::string>& frameChannels() {
  static const std::vector<std::string> kNames(channels::kFrameNames.begin(),
                                               channels::kFrameNames.end());
  return kNames;
}

const compositor::PixelLayout& gbufferLayout() {
  static const compositor::PixelLayout kLayout = [] {
    std::vector<std::string> names;
    for (int c = 0; c < channels::kGbufferCount; ++c)
      names.emplace_back(channels::kFrameNames[channels::kDepth.offset + c]);
    return compositor::PixelLayout::floats(names);
  }();
  return kLayout;
}

const compositor::PixelLayout& backLayerLayout() {
  static const compositor::PixelLayout kLayout = compositor::PixelLayout::floats({"Z"});
  return kLayout;
}

const compositor::PixelLayout& volumeLayout() {
  static const compositor::PixelLayout kLayout =
      compositor::PixelLayout::floats({"R", "G", "B", "A"});
  return kLayout;
}

}  // namespace cl
