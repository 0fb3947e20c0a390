#pragma once
// A headless OpenGL context through EGL for MuJoCo's offscreen renderer. The display
// is Mesa's surfaceless platform (llvmpipe: no GPU, no X server), or, where that
// platform is missing (NVIDIA's EGL on a GPU node), the first EGL device. The config
// is RGBA8 with depth 24 and stencil 8 and must allow pbuffers: Mesa's surfaceless
// configs offer nothing else. One context per renderer: a GL context is current on one
// thread at a time, so every simulator instance has its own and actor threads render
// concurrently; the process shares one display among them. A context is current only
// for the duration of a Binding, so an instance built on one thread renders on another.
namespace ho2::mujoco {

class EglContext {
 public:
  // Throws std::runtime_error saying what is missing and which Debian packages
  // provide it.
  EglContext();
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  // The context current on the calling thread while it lives.
  class Binding {
   public:
    explicit Binding(const EglContext& context);
    ~Binding();
    Binding(const Binding&) = delete;
    Binding& operator=(const Binding&) = delete;

   private:
    const EglContext& context_;
  };

 private:
  void* display_;
  void* context_ = nullptr;
};

}  // namespace ho2::mujoco
