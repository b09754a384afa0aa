// exr_equal A.exr B.exr: exit 0 if both images have the same size, channels and bits in every
// float; otherwise print the first difference and the count, exit 1.
#include <OpenImageIO/imageio.h>

#include <cstdio>
#include <cstring>
#include <vector>

namespace {

bool load(const char* path, OIIO::ImageSpec& spec, std::vector<float>& pixels) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    std::fprintf(stderr, "%s: %s\n", path, OIIO::geterror().c_str());
    return false;
  }
  spec = in->spec();
  pixels.resize(static_cast<std::size_t>(spec.width) * spec.height * spec.nchannels);
  return in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: exr_equal A.exr B.exr\n");
    return 2;
  }
  OIIO::ImageSpec a, b;
  std::vector<float> pa, pb;
  if (!load(argv[1], a, pa) || !load(argv[2], b, pb)) return 2;
  if (a.width != b.width || a.height != b.height || a.channelnames != b.channelnames) {
    std::fprintf(stderr, "size or channels differ: %dx%d vs %dx%d\n", a.width, a.height, b.width,
                 b.height);
    return 1;
  }
  std::size_t differing = 0;
  for (std::size_t i = 0; i < pa.size(); ++i) {
    if (std::memcmp(&pa[i], &pb[i], sizeof(float)) == 0) continue;
    if (differing++ == 0) {
      const std::size_t pixel = i / a.nchannels;
      std::fprintf(stderr, "first difference at pixel (%zu, %zu) channel %s: %.9g vs %.9g\n",
                   pixel % a.width, pixel / a.width, a.channelnames[i % a.nchannels].c_str(), pa[i],
                   pb[i]);
    }
  }
  if (differing != 0) {
    std::fprintf(stderr, "%zu of %zu floats differ\n", differing, pa.size());
    return 1;
  }
  std::printf("identical: %dx%d, %d channels\n", a.width, a.height, a.nchannels);
  return 0;
}
