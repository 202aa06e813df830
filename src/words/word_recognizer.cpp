#include "words/word_recognizer.h"

#include <pocketsphinx.h>
#include <sphinxbase/err.h>
#include <sphinxbase/logmath.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <sstream>

#include "core/error.h"
#include "core/file.h"
#include "core/parallel.h"

namespace speechface::words {
namespace fs = std::filesystem;

namespace {

constexpr int kFrameSamples = 160;  // 10 ms at 16 kHz: PocketSphinx's frame rate too
constexpr double kFrameSeconds = 0.01;

fs::path acoustic_dir(const fs::path& model) { return model / "en-us"; }
fs::path language_model(const fs::path& model) { return model / "en-us.lm.bin"; }
fs::path dictionary_file(const fs::path& model) { return model / "cmudict-en-us.dict"; }

// sphinxbase's set-up and tear-down touch process-wide state (its argument tables, log
// file, feature caches): decoders are made and freed one at a time; decoding runs in
// parallel on separate decoders.
std::mutex& lifecycle_lock() {
  static std::mutex m;
  return m;
}

// One decoder: one owner of the ps_decoder_t and its configuration.
class Decoder {
 public:
  // `shared`: false only in the probe's child process, which is single-threaded and may be
  // ended by sphinxbase's exit() inside ps_init, whose exit handlers free the parent's
  // decoders: holding the lock then would deadlock the child.
  explicit Decoder(const fs::path& model, bool shared = true) : shared_(shared) {
    std::unique_lock<std::mutex> lock(lifecycle_lock(), std::defer_lock);
    if (shared_) lock.lock();
    // The library logs every setting to stderr unless told otherwise; our errors say enough.
    static std::once_flag quiet;
    std::call_once(quiet, [] { err_set_logfp(nullptr); });
    const std::string hmm = acoustic_dir(model).string(), lm = language_model(model).string(),
                      dict = dictionary_file(model).string();
    // PocketSphinx's own beams (-beam 1e-48, -wbeam 7e-29, -pbeam 1e-48) and its best path
    // over the lattice (for the posteriors): what its en-us model was tuned with.
    // -remove_silence no: every frame is decoded, so the words' times are the recording's.
    config_ = cmd_ln_init(nullptr, ps_args(), TRUE, "-hmm", hmm.c_str(), "-lm", lm.c_str(), "-dict", dict.c_str(),
                          "-remove_silence", "no", "-bestpath", "yes", "-logfn", "/dev/null", nullptr);
    if (!config_) throw Error(model.string() + ": PocketSphinx refused its configuration (a damaged model folder?)");
    decoder_ = ps_init(config_);
    if (!decoder_) {
      cmd_ln_free_r(config_);
      throw Error(model.string() + ": PocketSphinx could not load its model from this folder (en-us/, en-us.lm.bin, "
                                   "cmudict-en-us.dict): damaged or of another version");
    }
  }
  ~Decoder() {
    std::unique_lock<std::mutex> lock(lifecycle_lock(), std::defer_lock);
    if (shared_) lock.lock();
    ps_free(decoder_);
    cmd_ln_free_r(config_);
  }
  Decoder(const Decoder&) = delete;
  Decoder& operator=(const Decoder&) = delete;

  std::vector<RecognizedWord> decode(std::span<const float> samples, double offset_s, const Pronunciations& dictionary,
                                     double min_posterior) {
    std::vector<int16> pcm(samples.size());
    for (std::size_t i = 0; i < samples.size(); ++i)
      pcm[i] = static_cast<int16>(std::lround(std::clamp(samples[i], -1.0f, 1.0f) * 32767.0f));
    if (ps_start_utt(decoder_) < 0) throw Error("PocketSphinx could not start an utterance");
    if (ps_process_raw(decoder_, pcm.data(), pcm.size(), FALSE, TRUE) < 0)
      throw Error("PocketSphinx could not decode the audio");
    if (ps_end_utt(decoder_) < 0) throw Error("PocketSphinx could not end an utterance");
    std::vector<RecognizedWord> out;
    logmath_t* lmath = ps_get_logmath(decoder_);
    for (ps_seg_t* seg = ps_seg_iter(decoder_); seg; seg = ps_seg_next(seg)) {
      const std::string spelled = ps_seg_word(seg);
      // Fillers (<s>, </s>, <sil>, [NOISE], (NULL)) carry no phones to say.
      if (spelled.empty() || spelled.front() == '<' || spelled.front() == '[' || spelled.front() == '(') continue;
      int first = 0, last = 0;
      ps_seg_frames(seg, &first, &last);
      int32 acoustic = 0, language = 0, backoff = 0;
      const int32 log_posterior = ps_seg_prob(seg, &acoustic, &language, &backoff);
      RecognizedWord w;
      w.posterior = std::clamp(logmath_exp(lmath, log_posterior), 0.0, 1.0);
      if (w.posterior < min_posterior) continue;
      const auto entry = dictionary.entries.find(spelled);
      if (entry == dictionary.entries.end())
        throw Error("PocketSphinx decoded \"" + spelled + "\", which its dictionary does not hold");
      w.word = spelled.substr(0, spelled.find('('));
      w.phones = entry->second;
      w.start_s = offset_s + first * kFrameSeconds;
      w.end_s = offset_s + (last + 1) * kFrameSeconds;
      out.push_back(std::move(w));
    }
    return out;
  }

 private:
  bool shared_ = true;
  cmd_ln_t* config_ = nullptr;
  ps_decoder_t* decoder_ = nullptr;
};

// Decoders are made as workers need them (loading one takes ~0.5 s) and handed back, so
// there are never more than the threads that ran at once. One pool per recording: a decoder
// carries state from one utterance to the next (its cepstral mean), so kept across
// recordings it would make one recording's words depend on the one before.
struct DecoderPool {
  std::mutex lock;
  std::vector<std::unique_ptr<Decoder>> idle;

  std::unique_ptr<Decoder> take(const fs::path& model) {
    {
      const std::lock_guard<std::mutex> guard(lock);
      if (!idle.empty()) {
        std::unique_ptr<Decoder> d = std::move(idle.back());
        idle.pop_back();
        return d;
      }
    }
    return std::make_unique<Decoder>(model);
  }
  void give_back(std::unique_ptr<Decoder> d) {
    const std::lock_guard<std::mutex> guard(lock);
    idle.push_back(std::move(d));
  }
};

}  // namespace

fs::path default_model_dir() {
  if (const char* dir = std::getenv("SPEECHFACE_POCKETSPHINX_MODEL"); dir && *dir) return dir;
  return "/usr/share/pocketsphinx/model/en-us";
}

Pronunciations read_dictionary(const fs::path& path) {
  std::istringstream in(read_file(path, "the pronunciation dictionary", 64 * kMiB));
  Pronunciations d;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream words(line);
    std::string word, phone;
    if (!(words >> word)) continue;
    std::vector<std::string> phones;
    while (words >> phone) {
      // ARPAbet; some dictionaries mark stress with a digit: the HMMs have none.
      while (!phone.empty() && std::isdigit(static_cast<unsigned char>(phone.back()))) phone.pop_back();
      phones.push_back(phone);
    }
    if (phones.empty()) throw Error(FileLoc{path.string(), line_no, 1}, "\"" + word + "\" has no phones");
    d.entries[word] = std::move(phones);
  }
  if (d.entries.empty()) fail_in_file(path, "holds no pronunciations");
  return d;
}

std::vector<Chunk> speech_chunks(std::span<const float> samples, const WordRecognizerOptions& options) {
  const std::size_t frames = samples.size() / kFrameSamples;
  std::vector<double> level(frames);
  for (std::size_t f = 0; f < frames; ++f) {
    double energy = 0;
    for (int i = 0; i < kFrameSamples; ++i) {
      const double s = samples[f * kFrameSamples + static_cast<std::size_t>(i)];
      energy += s * s;
    }
    level[f] = 10.0 * std::log10(energy / kFrameSamples + 1e-12);
  }
  std::vector<Chunk> chunks;
  if (frames == 0) return chunks;
  // Quiet = 30 dB below the level loud frames reach (their 95th percentile): the recording's
  // own scale, not a fixed one.
  std::vector<double> sorted = level;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(frames * 95 / 100), sorted.end());
  const double loud = sorted[frames * 95 / 100];
  if (loud < -70.0) return chunks;  // digital silence: nothing to decode
  const double quiet = loud - 30.0;
  const auto min_pause = static_cast<std::size_t>(options.min_pause_s / kFrameSeconds);
  const auto max_chunk = static_cast<std::size_t>(options.max_chunk_s / kFrameSeconds);
  std::size_t start = 0;
  std::size_t f = 0;
  while (f < frames) {
    // A pause: a run of quiet frames at least min_pause long; the chunk ends in its middle.
    if (level[f] < quiet) {
      std::size_t end = f;
      while (end < frames && level[end] < quiet) ++end;
      if (end - f >= min_pause && f > start) {
        const std::size_t cut = f + (end - f) / 2;
        chunks.push_back({start * kFrameSamples, cut * kFrameSamples});
        start = cut;
      }
      f = end;
      continue;
    }
    if (f - start >= max_chunk) {
      // No pause in max_chunk: cut at the quietest frame of its last third.
      const std::size_t from = start + max_chunk * 2 / 3;
      const std::size_t cut = static_cast<std::size_t>(
          std::min_element(level.begin() + static_cast<long>(from), level.begin() + static_cast<long>(f)) - level.begin());
      chunks.push_back({start * kFrameSamples, cut * kFrameSamples});
      start = cut;
    }
    ++f;
  }
  chunks.push_back({start * kFrameSamples, samples.size()});
  // A chunk with no loud frame holds nothing to say.
  std::erase_if(chunks, [&](const Chunk& c) {
    for (std::size_t g = c.first / kFrameSamples; g < std::min(frames, c.last / kFrameSamples); ++g)
      if (level[g] >= quiet) return false;
    return true;
  });
  return chunks;
}

WordRecognizer::WordRecognizer(WordRecognizerOptions options) : options_(std::move(options)) {
  const fs::path& model = options_.model_dir;
  std::error_code ec;
  if (!fs::is_directory(acoustic_dir(model), ec))
    fail_in_file(acoustic_dir(model), "the PocketSphinx acoustic model folder is missing (Debian's pocketsphinx-en-us "
                                      "installs it; SPEECHFACE_POCKETSPHINX_MODEL names another model folder)");
  for (const fs::path& p : {acoustic_dir(model) / "mdef", acoustic_dir(model) / "means"})
    require_regular_file(p, "a part of the PocketSphinx acoustic model", kMaxImageFileBytes);
  require_regular_file(language_model(model), "the PocketSphinx language model", kMaxImageFileBytes);
  dictionary_ = read_dictionary(dictionary_file(model));
  // PocketSphinx ends the process (exit(1) inside sphinxbase's E_FATAL) on a model file it
  // cannot read, so a first decoder is made in a child process: a damaged model is then an
  // error naming it here, not the end of the program in a worker thread later.
  std::fflush(nullptr);  // the child may exit() through stdio: nothing buffered to write twice
  const pid_t child = ::fork();
  if (child < 0) throw Error(std::string("cannot check the PocketSphinx model: fork: ") + std::strerror(errno));
  if (child == 0) {
    try {
      Decoder probe(model, false);
    } catch (...) {
      ::_exit(2);
    }
    ::_exit(0);
  }
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw Error(model.string() + ": PocketSphinx could not load its model from this folder (en-us/, en-us.lm.bin, "
                                 "cmudict-en-us.dict): damaged, or of another version");
}

WordRecognizer::~WordRecognizer() = default;

std::vector<RecognizedWord> WordRecognizer::recognize(std::span<const float> samples) const {
  const std::vector<Chunk> chunks = speech_chunks(samples, options_);
  std::vector<std::vector<RecognizedWord>> found(chunks.size());
  DecoderPool pool;
  parallel_for(chunks.size(), options_.threads, [&](std::size_t c) {
    std::unique_ptr<Decoder> decoder = pool.take(options_.model_dir);
    const Chunk& k = chunks[c];
    found[c] = decoder->decode(samples.subspan(k.first, k.last - k.first),
                               static_cast<double>(k.first) / (kFrameSamples / kFrameSeconds), dictionary_,
                               options_.min_word_posterior);
    pool.give_back(std::move(decoder));
  });
  std::vector<RecognizedWord> words;
  for (auto& f : found) words.insert(words.end(), std::make_move_iterator(f.begin()), std::make_move_iterator(f.end()));
  return words;
}

}  // namespace speechface::words
