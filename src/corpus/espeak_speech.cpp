#include "corpus/espeak_speech.h"

#include <espeak-ng/speak_lib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <mutex>

#include "core/error.h"

namespace speechface::corpus {

// Why a child process: espeak-ng carries synthesis state from one call to the next (its
// pitch-flutter phase, among others), so the same word spoken twice in one process gives
// slightly different samples and phone times, depending on what was spoken before. And
// it cannot be re-initialised in a process (espeak_Terminate + espeak_Initialize hangs
// in 1.51). A fresh process per utterance gives the bytes of a first call, every time.
namespace {

// Result codes the child reports.
enum ChildStatus : int32_t { kOk = 0, kInitFailed = 1, kVoiceUnknown = 2, kBadParameter = 3, kSynthFailed = 4 };

int collect(short* wav, int count, espeak_EVENT* events) {
  auto* out = static_cast<EspeakUtterance*>(events->user_data);
  if (out == nullptr) return 0;
  if (wav != nullptr && count > 0) out->samples.insert(out->samples.end(), wav, wav + count);
  for (espeak_EVENT* ev = events; ev->type != espeakEVENT_LIST_TERMINATED; ++ev) {
    if (ev->type == espeakEVENT_WORD) out->phonemes.push_back({kWordBoundary, static_cast<int64_t>(ev->sample)});
    if (ev->type != espeakEVENT_PHONEME) continue;
    // id.string holds up to 8 bytes and is NUL-terminated only when shorter.
    char name[9] = {};
    std::memcpy(name, ev->id.string, 8);
    out->phonemes.push_back({name, static_cast<int64_t>(ev->sample)});
  }
  return 0;  // 0 = go on synthesising
}

ChildStatus synthesize_here(const std::string& text, const EspeakVoice& voice, EspeakUtterance& out) {
  // SYNCHRONOUS: espeak_Synth returns when done, handing audio and events to the callback.
  out.sample_rate = espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, nullptr,
                                      espeakINITIALIZE_PHONEME_EVENTS | espeakINITIALIZE_DONT_EXIT);
  if (out.sample_rate <= 0) return kInitFailed;
  espeak_SetSynthCallback(collect);
  if (espeak_SetVoiceByName(voice.name.c_str()) != EE_OK) return kVoiceUnknown;
  if (espeak_SetParameter(espeakRATE, voice.rate_wpm, 0) != EE_OK ||
      espeak_SetParameter(espeakPITCH, voice.pitch, 0) != EE_OK ||
      espeak_SetParameter(espeakRANGE, voice.pitch_range, 0) != EE_OK)
    return kBadParameter;
  if (espeak_Synth(text.c_str(), text.size() + 1, 0, POS_CHARACTER, 0, espeakCHARS_UTF8, nullptr, &out) != EE_OK)
    return kSynthFailed;
  return kOk;
}

// The pipe protocol: status, rate, samples, then each phoneme as (length, name, sample).
class PipeWriter {
 public:
  explicit PipeWriter(int fd) : fd_(fd) {}
  void bytes(const void* data, size_t n) {
    const auto* p = static_cast<const char*>(data);
    while (n > 0) {
      const ssize_t w = ::write(fd_, p, n);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) ::_exit(3);
      p += w;
      n -= static_cast<size_t>(w);
    }
  }
  template <class T> void value(T v) { bytes(&v, sizeof v); }

 private:
  int fd_;
};

class PipeReader {
 public:
  explicit PipeReader(int fd) : fd_(fd) {}
  bool bytes(void* data, size_t n) {
    auto* p = static_cast<char*>(data);
    while (n > 0) {
      const ssize_t r = ::read(fd_, p, n);
      if (r < 0 && errno == EINTR) continue;
      if (r <= 0) return false;
      p += r;
      n -= static_cast<size_t>(r);
    }
    return true;
  }
  template <class T> bool value(T& v) { return bytes(&v, sizeof v); }

 private:
  int fd_;
};

[[noreturn]] void run_child(int fd, const std::string& text, const EspeakVoice& voice) {
  EspeakUtterance out;
  const ChildStatus status = synthesize_here(text, voice, out);
  PipeWriter w(fd);
  w.value(static_cast<int32_t>(status));
  if (status == kOk) {
    w.value(static_cast<int32_t>(out.sample_rate));
    w.value(static_cast<uint64_t>(out.samples.size()));
    w.bytes(out.samples.data(), out.samples.size() * sizeof(int16_t));
    w.value(static_cast<uint64_t>(out.phonemes.size()));
    for (const EspeakPhoneme& p : out.phonemes) {
      w.value(static_cast<uint8_t>(p.name.size()));
      w.bytes(p.name.data(), p.name.size());
      w.value(p.start_sample);
    }
  }
  ::close(fd);
  ::_exit(0);  // no atexit handlers, no flushing of the parent's buffers
}

// Closes a file descriptor when it leaves scope.
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

EspeakUtterance synthesize_with_espeak(const std::string& text, const EspeakVoice& voice) {
  static std::mutex one_at_a_time;  // fork from one thread at a time
  std::lock_guard lock(one_at_a_time);
  int fds[2];
  if (::pipe(fds) != 0) throw Error(std::string("cannot create a pipe for espeak-ng: ") + std::strerror(errno));
  Fd read_end{fds[0]};
  Fd write_end{fds[1]};
  const pid_t pid = ::fork();
  if (pid < 0) throw Error(std::string("cannot start the espeak-ng process: ") + std::strerror(errno));
  if (pid == 0) {
    ::close(read_end.fd);
    run_child(write_end.fd, text, voice);
  }
  ::close(write_end.fd);
  write_end.fd = -1;

  EspeakUtterance out;
  PipeReader r(read_end.fd);
  int32_t status = -1, rate = 0;
  bool ok = r.value(status);
  if (ok && status == kOk) {
    uint64_t n = 0;
    ok = r.value(rate) && r.value(n) && n < (1ull << 31);
    if (ok) {
      out.sample_rate = rate;
      out.samples.resize(n);
      ok = r.bytes(out.samples.data(), n * sizeof(int16_t)) && r.value(n) && n < (1ull << 24);
    }
    for (uint64_t i = 0; ok && i < n; ++i) {
      uint8_t len = 0;
      EspeakPhoneme p;
      ok = r.value(len);
      p.name.resize(len);
      ok = ok && r.bytes(p.name.data(), len) && r.value(p.start_sample);
      out.phonemes.push_back(std::move(p));
    }
  }
  int wait_status = 0;
  while (::waitpid(pid, &wait_status, 0) < 0 && errno == EINTR) {
  }
  if (!ok || !WIFEXITED(wait_status) || WEXITSTATUS(wait_status) != 0)
    throw Error("the espeak-ng process failed while speaking \"" + text + "\"");
  switch (status) {
    case kOk: break;
    case kInitFailed: throw Error("espeak-ng could not be initialised (is espeak-ng-data installed?)");
    case kVoiceUnknown: throw Error("espeak-ng does not know the voice '" + voice.name + "' (see `espeak-ng --voices`)");
    case kBadParameter:
      throw Error("espeak-ng refused rate " + std::to_string(voice.rate_wpm) + ", pitch " + std::to_string(voice.pitch) +
                  " or range " + std::to_string(voice.pitch_range));
    default: throw Error("espeak-ng failed to synthesise \"" + text + "\"");
  }
  if (out.samples.empty() || out.phonemes.empty()) throw Error("espeak-ng produced no speech for \"" + text + "\"");
  return out;
}

}  // namespace speechface::corpus
