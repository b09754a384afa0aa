#include "node/passes/freepath_probe.hpp"

#include <glm/vec4.hpp>

#include <chrono>
#include <string>

#include "node/gl/check.hpp"

namespace cl {

FreePathProbe::FreePathProbe(const VolumeSettings& settings, const VolumeData& data)
    : volume_(settings, data, glm::vec3(0.0f, 1.0f, 0.0f)),
      program_(gl::Program::compute("volume/probe.comp", volume_.defines())) {}

ProbeResult FreePathProbe::run(const std::vector<ProbeRay>& rays, int samples, int seed,
                               ProbeTrace trace) {
  std::vector<glm::vec4> packed;
  for (const ProbeRay& r : rays) {
    packed.emplace_back(r.origin, r.t0);
    packed.emplace_back(r.direction, r.t1);
  }
  gl::Buffer in = gl::Buffer::create(), out = gl::Buffer::create();
  glNamedBufferStorage(in.id(), static_cast<GLsizeiptr>(packed.size() * sizeof(glm::vec4)),
                       packed.data(), 0);
  glNamedBufferStorage(out.id(), static_cast<GLsizeiptr>(samples) * 2 * sizeof(float), nullptr,
                       GL_MAP_READ_BIT);
  volume_.clearCounters();
  volume_.bind();
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, in.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, out.id());
  program_.use();
  glUniform1i(0, samples);
  glUniform1i(1, static_cast<int>(rays.size()));
  glUniform1i(2, seed);
  glUniform1i(3, static_cast<int>(trace));
  glFinish();
  const auto start = std::chrono::steady_clock::now();
  glDispatchCompute(static_cast<GLuint>((samples + 63) / 64), 1, 1);
  glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT | GL_SHADER_STORAGE_BARRIER_BIT);
  glFinish();
  ProbeResult r;
  r.milliseconds =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  std::vector<float> raw(static_cast<std::size_t>(samples) * 2);
  glGetNamedBufferSubData(out.id(), 0, static_cast<GLsizeiptr>(raw.size() * sizeof(float)),
                          raw.data());
  r.distance.resize(samples);
  r.transmittance.resize(samples);
  for (int i = 0; i < samples; ++i) r.distance[i] = raw[2 * i], r.transmittance[i] = raw[2 * i + 1];
  r.counters = volume_.readCounters();
  gl::checkGl("free-path probe");
  return r;
}

}  // namespace cl
