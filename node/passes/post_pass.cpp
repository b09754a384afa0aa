#include "node/passes/post_pass.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include "core/check.hpp"
#include "node/gl/check.hpp"

namespace cl {

namespace {

gl::Texture filteredTexture(int width, int height) {
  gl::Texture t = gl::makeTexture2D(GL_RGBA32F, width, height);
  glTextureParameteri(t.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTextureParameteri(t.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(t.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(t.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return t;
}

void dispatch(int width, int height) {
  glDispatchCompute(static_cast<GLuint>((width + 7) / 8), static_cast<GLuint>((height + 7) / 8), 1);
  glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT |
                  GL_TEXTURE_UPDATE_BARRIER_BIT);
}

}  // namespace

PostPass::PostPass(const BloomSettings& bloom, const TonemapSettings& tonemap, int width,
                   int height, const DofSettings& dof, float fovYDegrees)
    : bloom_(bloom),
      tonemap_(tonemap),
      dof_(dof),
      fovY_(fovYDegrees),
      width_(width),
      height_(height),
      kernel_(gaussianKernel(bloom.sigma, bloom.method, bloom.taps)),
      params_(gl::Buffer::create()),
      taps_(gl::Buffer::create()),
      dofTaps_(gl::Buffer::create()),
      bright_(gl::Program::compute("post/bright.comp")),
      blur_(gl::Program::compute("post/blur.comp", {{"BILINEAR", kernel_.bilinear ? "1" : "0"}})),
      compose_(gl::Program::compute("post/compose.comp")),
      dofProgram_(gl::Program::compute(
          "post/dof.comp", {{"FULL", dof.method == FilterMethod::kImportance ? "0" : "1"}})),
      hdr_(filteredTexture(width, height)),
      a_(filteredTexture(width, height)),
      b_(filteredTexture(width, height)),
      display_(filteredTexture(width, height)),
      focused_(filteredTexture(width, height)) {
  glNamedBufferStorage(params_.id(), sizeof(PostBlock), nullptr, GL_DYNAMIC_STORAGE_BIT);
  glNamedBufferStorage(taps_.id(), static_cast<GLsizeiptr>(kernel_.taps.size() * sizeof(FilterTap)),
                       kernel_.taps.data(), 0);
  const std::vector<FilterTap> disk = diskTaps(dofTapCount(dof));
  glNamedBufferStorage(dofTaps_.id(), static_cast<GLsizeiptr>(disk.size() * sizeof(FilterTap)),
                       disk.data(), 0);
  gl::checkGl("creating the post pass");
}

void PostPass::upload(const compositor::Image& image, GLuint texture) const {
  CL_CHECK_EQ(image.width(), width_);
  CL_CHECK_EQ(image.height(), height_);
  CL_CHECK_GE(image.channelCount(), 3);
  // Rows as they come (top first): every filter here is symmetric, so the orientation in the
  // texture does not matter as long as the download reads it the same way.
  // Alpha carries the view depth for the depth of field (+inf: nothing hit, or no Z channel).
  const int z = image.channelIndex("Z");
  std::vector<float> rgba(static_cast<std::size_t>(width_) * height_ * 4);
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x) {
      float* o = &rgba[(static_cast<std::size_t>(y) * width_ + x) * 4];
      for (int c = 0; c < 3; ++c) o[c] = image.at(x, y, c);
      o[3] = z >= 0 ? image.at(x, y, z) : std::numeric_limits<float>::infinity();
    }
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTextureSubImage2D(texture, 0, 0, 0, width_, height_, GL_RGBA, GL_FLOAT, rgba.data());
}

compositor::Image PostPass::download(GLuint texture) const {
  std::vector<float> rgba(static_cast<std::size_t>(width_) * height_ * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glGetTextureImage(texture, 0, GL_RGBA, GL_FLOAT, static_cast<GLsizei>(rgba.size() * 4),
                    rgba.data());
  gl::checkGl("reading the post result");
  compositor::Image out(width_, height_, {"R", "G", "B"});
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x)
      for (int c = 0; c < 3; ++c)
        out.at(x, y, c) = rgba[(static_cast<std::size_t>(y) * width_ + x) * 4 + c];
  return out;
}

void PostPass::blurInto(GLuint source, GLuint target) {
  // Horizontal into a_, then vertical into target.
  blur_.use();
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, taps_.id());
  glUniform1i(2, static_cast<GLint>(kernel_.taps.size()));
  glBindTextureUnit(0, source);
  glBindImageTexture(0, a_.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA32F);
  glUniform2i(1, 1, 0);
  dispatch(width_, height_);
  glBindTextureUnit(0, a_.id());
  glBindImageTexture(0, target, 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA32F);
  glUniform2i(1, 0, 1);
  dispatch(width_, height_);
}

compositor::Image PostPass::blur(const compositor::Image& rgb) {
  upload(rgb, hdr_.id());
  blurInto(hdr_.id(), b_.id());
  glBindTextureUnit(0, 0);
  return download(b_.id());
}

void PostPass::setParameters(double logAverage) {
  const double tanHalf = std::tan(0.5 * static_cast<double>(fovY_) * 3.14159265358979 / 180.0);
  const float cocScale =
      static_cast<float>(dof_.aperture * height_ / (4.0 * tanHalf * dof_.focusDistance));
  const PostBlock block{
      glm::vec4(bloom_.threshold, bloom_.intensity, bloom_.enabled ? 1.0f : 0.0f, 0.0f),
      glm::vec4(tonemap_.exposure, tonemap_.key, tonemap_.white, static_cast<float>(logAverage)),
      glm::vec4(dof_.focusDistance, cocScale, dof_.maxRadius, 0.0f)};
  glNamedBufferSubData(params_.id(), 0, sizeof block, &block);
  glBindBufferBase(GL_UNIFORM_BUFFER, kPostParamsBinding, params_.id());
}

int PostPass::dofFetches() const {
  // Per pixel at the largest circle: the importance taps fetch colour and depth each.
  return dof_.method == FilterMethod::kImportance ? 2 * dofTapCount(dof_)
                                                  : diskTexels(dof_.maxRadius);
}

void PostPass::runDof() {
  dofProgram_.use();
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, dofTaps_.id());
  glUniform1i(2, dofTapCount(dof_));
  glBindTextureUnit(0, hdr_.id());
  glBindImageTexture(0, focused_.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA32F);
  dispatch(width_, height_);
}

compositor::Image PostPass::depthOfField(const compositor::Image& frame) {
  setParameters(1.0);
  upload(frame, hdr_.id());
  runDof();
  glBindTextureUnit(0, 0);
  return download(focused_.id());
}

compositor::Image PostPass::run(const compositor::Image& hdr, double logAverage) {
  setParameters(logAverage);
  upload(hdr, hdr_.id());
  // The lens first (the depth of field of the scene), then the glow and the display transform.
  if (dof_.enabled) runDof();
  const GLuint source = dof_.enabled ? focused_.id() : hdr_.id();
  if (bloom_.enabled) {
    bright_.use();
    glBindTextureUnit(0, source);
    glBindImageTexture(0, b_.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA32F);
    dispatch(width_, height_);
    blurInto(b_.id(), b_.id());  // the horizontal pass reads b_ into a_, the vertical a_ into b_
  }
  compose_.use();
  glBindTextureUnit(0, source);
  glBindTextureUnit(1, b_.id());
  glBindImageTexture(0, display_.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA32F);
  dispatch(width_, height_);
  for (GLuint unit = 0; unit < 2; ++unit) glBindTextureUnit(unit, 0);
  gl::checkGl("post pass");
  return download(display_.id());
}

}  // namespace cl
