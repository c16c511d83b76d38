// video.cpp — VideoWriter (video.hpp): frames scaled and coloured here, encoded and muxed
// by ffmpeg's libraries into a custom AVIOContext over an OutputFiles stream.
#include "mode13/video.hpp"

#include "ffmpeg.hpp"  // ffmpeg's headers, and its functions opened at the first video

#include <algorithm>
#include <array>
#include <cctype>
#include <cstring>
#include <exception>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "mode13/files.hpp"
#include "mode13/music.hpp"

namespace mode13 {
namespace {

// What each format is made of. The encoders' settings are chosen for flat-coloured pixel
// art: x264's animation tuning at CRF 18, VP9 at CRF 24 (constant quality), FFV1 version 3
// with its Golomb-Rice coder, whose run mode takes a row of one colour in a few bits (on the
// example demo a quarter of the range coder's size, in less time).
struct FormatSpec {
  VideoFormat format;
  const char* extension;
  const char* muxer;
  const char* video_codec;
  AVPixelFormat pixels;
  const char* video_options;  // av_dict_parse_string: key=value:key=value
  const char* audio_codec;
  AVSampleFormat samples;
  int64_t audio_bit_rate;  // 0: the encoder's own (lossless)
};

constexpr std::array<FormatSpec, 3> kFormats{{
    {VideoFormat::Mp4, ".mp4", "mp4", "libx264", AV_PIX_FMT_YUV420P, "preset=medium:tune=animation:crf=18",
     "aac", AV_SAMPLE_FMT_FLTP, 192000},
    {VideoFormat::WebM, ".webm", "webm", "libvpx-vp9", AV_PIX_FMT_YUV420P,
     "deadline=good:cpu-used=4:crf=24:row-mt=0", "libopus", AV_SAMPLE_FMT_S16, 160000},
    {VideoFormat::Mkv, ".mkv", "matroska", "ffv1", AV_PIX_FMT_BGR0, "level=3:coder=rice:slicecrc=1",
     "flac", AV_SAMPLE_FMT_S16, 0},
}};

const FormatSpec& spec_of(VideoFormat format) {
  for (const FormatSpec& f : kFormats)
    if (f.format == format) return f;
  throw std::logic_error("VideoWriter: an unknown VideoFormat");
}

std::string av_message(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  return text;
}

std::string size_text(int width, int height) { return std::to_string(width) + "x" + std::to_string(height); }

// ffmpeg's own log down to its errors, unless the program chose a level of its own (INFO is
// the default): x264 and libvpx report their settings at INFO.
void quiet_ffmpeg_log() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (av_log_get_level() == AV_LOG_INFO) av_log_set_level(AV_LOG_ERROR);
  });
}

}  // namespace

VideoFormat video_format(const std::string& path) {
  std::string lower = path;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  for (const FormatSpec& f : kFormats)
    if (lower.ends_with(f.extension) && lower.size() > std::strlen(f.extension)) return f.format;
  throw std::invalid_argument("VideoWriter: " + path +
                              ": not a video file name (expected .mp4, .webm or .mkv)");
}

Aspect video_aspect(int width, int height) {
  for (int k = 1; k <= kMaxVideoScale; ++k)
    for (const Aspect aspect : {Aspect::Display4x3, Aspect::Square})
      if (width == video_width(k) && height == video_height(aspect, k)) return aspect;
  throw std::invalid_argument(size_text(width, height) +
                              " is no video size: 4:3 is 320k x 240k (320x240, 640x480, 960x720, "
                              "1280x960, ...) and square 320k x 200k (320x200, 640x400, 1280x800, ...), "
                              "k = 1.." + std::to_string(kMaxVideoScale));
}

// ---- The file: an AVIOContext writing an OutputFiles stream --------------------------------

namespace {

constexpr int kIoBufferBytes = 1 << 16;
constexpr size_t kSoundFrame = 4096;  // sample frames an audio frame, for an encoder that lets us choose

// A write that fails keeps its IoError for VideoWriter to throw once ffmpeg returns (an
// exception must not cross ffmpeg's C frames); the OutputFiles have rolled back by then.
struct Sink {
  OutputFiles files;
  size_t stream = 0;
  int64_t position = 0, size = 0;
  std::exception_ptr error;

  // `Data` is uint8_t or const uint8_t, as this ffmpeg's avio_alloc_context declares it.
  template <typename Data>
  static int write(void* opaque, Data* data, int bytes) {
    Sink& s = *static_cast<Sink*>(opaque);
    try {
      s.files.write_at(s.stream, static_cast<uint64_t>(s.position),
                       std::string_view(reinterpret_cast<const char*>(data), static_cast<size_t>(bytes)));
      s.position += bytes;
      s.size = std::max(s.size, s.position);
      return bytes;
    } catch (...) {
      if (!s.error) s.error = std::current_exception();
      return AVERROR(EIO);
    }
  }
  static int64_t seek(void* opaque, int64_t offset, int whence) {
    Sink& s = *static_cast<Sink*>(opaque);
    if (whence & AVSEEK_SIZE) return s.size;
    int64_t to = offset;
    switch (whence & ~AVSEEK_FORCE) {
      case SEEK_SET: break;
      case SEEK_CUR: to += s.position; break;
      case SEEK_END: to += s.size; break;
      default: return AVERROR(EINVAL);
    }
    if (to < 0) return AVERROR(EINVAL);
    s.position = to;
    return to;
  }
};

}  // namespace

namespace {

// An encoder's first packets may lie before 0: Opus's pre-skip, which Matroska's CodecDelay
// puts before frame 0. libavformat up to 59.30.100 (FFmpeg 5.1) took the negative time for
// something Matroska cannot hold and moved every stream later to make it non-negative, so
// WebM's pictures came 6.5 ms after their sound. With those versions the sound's packets are
// moved by the pre-skip instead, which puts the blocks where later versions put them.
bool matroska_shifts_everything(const AVFormatContext* mux) {
  const bool matroska = std::strcmp(mux->oformat->name, "matroska") == 0 || std::strcmp(mux->oformat->name, "webm") == 0;
  return matroska && LIBAVFORMAT_VERSION_INT <= AV_VERSION_INT(59, 30, 100);
}

}  // namespace

// ---- The writer ---------------------------------------------------------------------------

struct VideoWriter::Impl {
  std::string path;
  VideoFormat format{};
  const FormatSpec* spec = nullptr;
  VideoOptions options;
  DemoClock clock;  // at options.rate: frame_sample for each frame's sound
  int64_t frames = 0;
  bool finished = false;

  Sink sink;
  AVIOContext* io = nullptr;
  AVFormatContext* mux = nullptr;
  AVCodecContext* video = nullptr;
  AVCodecContext* audio = nullptr;
  AVStream* video_stream = nullptr;
  AVStream* audio_stream = nullptr;
  AVFrame* rgb = nullptr;      // bgr0, the scaled frame in its palette's colours
  AVFrame* picture = nullptr;  // what the encoder takes (rgb itself for FFV1)
  AVFrame* sound = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* convert = nullptr;
  bool shift_sound = false;      // see matroska_shifts_everything
  std::vector<int16_t> pending;  // samples not yet in a whole audio frame
  int64_t samples_sent = 0;      // sample frames given to the audio encoder

  ~Impl() {
    sws_freeContext(convert);
    av_packet_free(&packet);
    if (picture != rgb) av_frame_free(&picture);
    av_frame_free(&rgb);
    av_frame_free(&sound);
    avcodec_free_context(&video);
    avcodec_free_context(&audio);
    avformat_free_context(mux);  // not the AVIOContext, which is ours
    if (io) av_freep(&io->buffer);
    avio_context_free(&io);
    // sink.files, destroyed after this, removes the temporary unless finish() committed it.
  }

  [[noreturn]] void fail(const std::string& what) const { throw IoError(path + ": cannot write: " + what); }
  // An error of ffmpeg's, or the sink's own IoError behind it.
  void check(int code, const char* what) const {
    if (sink.error) std::rethrow_exception(sink.error);
    if (code < 0) fail(std::string(what) + ": " + av_message(code));
  }

  AVCodecContext* open_encoder(const char* name, const char* kind, AVStream*& stream,
                               const std::function<void(AVCodecContext&)>& set, const char* settings);
  void open(const std::string& target);
  void send(AVCodecContext* encoder, AVStream* stream, const AVFrame* frame);
  void send_sound(size_t sample_frames);
};

AVCodecContext* VideoWriter::Impl::open_encoder(const char* name, const char* kind, AVStream*& stream,
                                                const std::function<void(AVCodecContext&)>& set,
                                                const char* settings) {
  const AVCodec* codec = avcodec_find_encoder_by_name(name);
  if (!codec) fail(std::string("this ffmpeg has no ") + name + " encoder (" + kind + " of " + spec->extension + ")");
  AVCodecContext* c = avcodec_alloc_context3(codec);
  if (!c) fail("out of memory");
  c->thread_count = 1;  // the same bytes on every run
  c->flags |= AV_CODEC_FLAG_BITEXACT;
  if (mux->oformat->flags & AVFMT_GLOBALHEADER) c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  set(*c);
  AVDictionary* dict = nullptr;
  if (settings) av_dict_parse_string(&dict, settings, "=", ":", 0);
  const int opened = avcodec_open2(c, codec, &dict);
  av_dict_free(&dict);
  if (opened < 0) {
    avcodec_free_context(&c);
    check(opened, name);
  }
  stream = avformat_new_stream(mux, nullptr);
  if (!stream) {
    avcodec_free_context(&c);
    fail("out of memory");
  }
  stream->time_base = c->time_base;
  const int copied = avcodec_parameters_from_context(stream->codecpar, c);
  if (copied < 0) avcodec_free_context(&c);
  check(copied, name);
  return c;
}

void VideoWriter::Impl::open(const std::string& target) {
  quiet_ffmpeg_log();
  check(avformat_alloc_output_context2(&mux, nullptr, spec->muxer, nullptr), spec->muxer);
  mux->flags |= AVFMT_FLAG_BITEXACT;  // no library versions, dates or random UIDs
  const int width = options.width, height = options.height, rate = options.rate;
  video = open_encoder(spec->video_codec, "the pictures", video_stream, [&](AVCodecContext& c) {
    c.width = width;
    c.height = height;
    c.pix_fmt = spec->pixels;
    c.time_base = AVRational{1, rate};
    c.framerate = AVRational{rate, 1};
    c.sample_aspect_ratio = AVRational{1, 1};  // square output pixels: the scaling made the aspect
    c.gop_size = spec->format == VideoFormat::Mkv ? rate : 2 * rate;  // a key frame a second or two
    if (spec->pixels == AV_PIX_FMT_YUV420P) {
      c.color_range = AVCOL_RANGE_MPEG;
      c.colorspace = AVCOL_SPC_BT709;
      c.color_primaries = AVCOL_PRI_BT709;
      c.color_trc = AVCOL_TRC_BT709;
    }
  }, spec->video_options);
  video_stream->avg_frame_rate = AVRational{rate, 1};
  if (options.sound)
    audio = open_encoder(spec->audio_codec, "the sound", audio_stream, [&](AVCodecContext& c) {
      c.sample_fmt = spec->samples;
      c.sample_rate = kMusicRate;
      c.time_base = AVRational{1, kMusicRate};
      av_channel_layout_default(&c.ch_layout, kMusicChannels);
      if (spec->audio_bit_rate) c.bit_rate = spec->audio_bit_rate;
    }, nullptr);

  rgb = av_frame_alloc();
  packet = av_packet_alloc();
  if (!rgb || !packet) fail("out of memory");
  rgb->format = AV_PIX_FMT_BGR0;
  rgb->width = width;
  rgb->height = height;
  check(av_frame_get_buffer(rgb, 0), "a picture buffer");
  picture = rgb;
  if (spec->pixels != AV_PIX_FMT_BGR0) {
    picture = av_frame_alloc();
    if (!picture) fail("out of memory");
    picture->format = spec->pixels;
    picture->width = width;
    picture->height = height;
    check(av_frame_get_buffer(picture, 0), "a picture buffer");
    // Full-range RGB to limited-range BT.709, bit-exact, so the same on every CPU.
    convert = sws_getContext(width, height, AV_PIX_FMT_BGR0, width, height, spec->pixels,
                             SWS_BICUBIC | SWS_ACCURATE_RND | SWS_BITEXACT, nullptr, nullptr, nullptr);
    if (!convert) fail("no conversion from RGB to " + std::string(av_get_pix_fmt_name(spec->pixels)));
    const int* bt709 = sws_getCoefficients(SWS_CS_ITU709);
    sws_setColorspaceDetails(convert, bt709, 1, bt709, 0, 0, 1 << 16, 1 << 16);
  }
  if (audio) {
    shift_sound = audio->initial_padding > 0 && matroska_shifts_everything(mux);
    sound = av_frame_alloc();
    if (!sound) fail("out of memory");
  }

  // The file last: nothing is made beside the target until the encoders are open.
  sink.stream = sink.files.add_stream(target);
  auto* buffer = static_cast<unsigned char*>(av_malloc(kIoBufferBytes));
  if (!buffer) fail("out of memory");
  io = avio_alloc_context(buffer, kIoBufferBytes, 1, &sink, nullptr, &Sink::write, &Sink::seek);
  if (!io) {
    av_free(buffer);
    fail("out of memory");
  }
  io->seekable = AVIO_SEEKABLE_NORMAL;
  mux->pb = io;
  check(avformat_write_header(mux, nullptr), "the header");
}

// Gives the encoder one frame (nullptr: the end) and muxes every packet it returns.
void VideoWriter::Impl::send(AVCodecContext* encoder, AVStream* stream, const AVFrame* frame) {
  check(avcodec_send_frame(encoder, frame), encoder->codec->name);
  for (;;) {
    const int got = avcodec_receive_packet(encoder, packet);
    if (got == AVERROR(EAGAIN) || got == AVERROR_EOF) return;
    check(got, encoder->codec->name);
    if (encoder == audio && shift_sound) {
      packet->pts += encoder->initial_padding;
      packet->dts += encoder->initial_padding;
    }
    av_packet_rescale_ts(packet, encoder->time_base, stream->time_base);
    packet->stream_index = stream->index;
    check(av_interleaved_write_frame(mux, packet), "a packet");  // it takes the packet's data
  }
}

// The first `sample_frames` of `pending` as one audio frame.
void VideoWriter::Impl::send_sound(size_t sample_frames) {
  sound->format = audio->sample_fmt;
  sound->sample_rate = audio->sample_rate;
  sound->nb_samples = static_cast<int>(sample_frames);
  check(av_channel_layout_copy(&sound->ch_layout, &audio->ch_layout), "the sound");
  check(av_frame_get_buffer(sound, 0), "a sound buffer");
  const int16_t* from = pending.data();
  if (audio->sample_fmt == AV_SAMPLE_FMT_S16) {
    std::memcpy(sound->data[0], from, sample_frames * kMusicChannels * sizeof(int16_t));
  } else {  // AV_SAMPLE_FMT_FLTP: a plane a channel, full scale 1.0
    for (int c = 0; c < kMusicChannels; ++c) {
      auto* plane = reinterpret_cast<float*>(sound->data[c]);
      for (size_t i = 0; i < sample_frames; ++i) plane[i] = from[i * kMusicChannels + c] / 32768.0f;
    }
  }
  sound->pts = samples_sent;
  samples_sent += static_cast<int64_t>(sample_frames);
  pending.erase(pending.begin(), pending.begin() + static_cast<ptrdiff_t>(sample_frames * kMusicChannels));
  send(audio, audio_stream, sound);
  av_frame_unref(sound);
}

VideoWriter::VideoWriter(const std::string& path, const VideoOptions& options) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.path = path;
  m.format = video_format(path);
  m.spec = &spec_of(m.format);
  video_aspect(options.width, options.height);
  if (options.rate < 1 || options.rate > kMaxVideoRate)
    throw std::invalid_argument("VideoWriter: rate " + std::to_string(options.rate) + " is outside 1.." +
                                std::to_string(kMaxVideoRate) + " frames a second");
  m.options = options;
  m.clock.rate = options.rate;
  m.open(path);
}

VideoWriter::~VideoWriter() = default;

const std::string& VideoWriter::path() const { return impl_->path; }
VideoFormat VideoWriter::format() const { return impl_->format; }
const VideoOptions& VideoWriter::options() const { return impl_->options; }
int64_t VideoWriter::frames() const { return impl_->frames; }

size_t VideoWriter::samples_for(int64_t frame) const {
  if (frame < 0 || frame >= kMaxDemoFrames)
    throw std::invalid_argument("VideoWriter::samples_for: frame " + std::to_string(frame) + " is outside 0.." +
                                std::to_string(kMaxDemoFrames - 1));
  if (!impl_->options.sound) return 0;
  const DemoClock& clock = impl_->clock;
  return static_cast<size_t>(kMusicChannels * (frame_sample(clock, frame + 1) - frame_sample(clock, frame)));
}

void VideoWriter::add_frame(const Frame& frame, const Palette& palette, std::span<const int16_t> samples) {
  Impl& m = *impl_;
  if (m.finished) throw std::logic_error("VideoWriter::add_frame: " + m.path + " is already finished");
  const size_t want = samples_for(m.frames);
  if (samples.size() != want)
    throw std::invalid_argument("VideoWriter::add_frame: frame " + std::to_string(m.frames) + " of " + m.path +
                                " carries " + std::to_string(want) + " samples (" +
                                (m.options.sound ? std::to_string(want / kMusicChannels) + " stereo sample frames"
                                                 : std::string("a video without sound")) +
                                "), not " + std::to_string(samples.size()));

  // The scaled indices in their colours, then (for a lossy format) to YUV.
  const std::vector<uint8_t> indices = scale_frame(frame, m.options.width, m.options.height, "VideoWriter::add_frame");
  std::array<std::array<uint8_t, 4>, 256> bgr0{};
  for (int i = 0; i < 256; ++i) bgr0[i] = {palette.colors[i].b, palette.colors[i].g, palette.colors[i].r, 0};
  m.check(av_frame_make_writable(m.rgb), "a picture buffer");
  for (int y = 0; y < m.options.height; ++y) {
    uint8_t* to = m.rgb->data[0] + static_cast<ptrdiff_t>(y) * m.rgb->linesize[0];
    const uint8_t* from = indices.data() + static_cast<size_t>(y) * m.options.width;
    for (int x = 0; x < m.options.width; ++x, to += 4) std::memcpy(to, bgr0[from[x]].data(), 4);
  }
  if (m.picture != m.rgb) {
    m.check(av_frame_make_writable(m.picture), "a picture buffer");
    sws_scale(m.convert, m.rgb->data, m.rgb->linesize, 0, m.options.height, m.picture->data, m.picture->linesize);
  }
  m.picture->pts = m.frames;
  m.send(m.video, m.video_stream, m.picture);

  if (m.audio) {
    m.pending.insert(m.pending.end(), samples.begin(), samples.end());
    // Whole frames of the encoder's size (FLAC's may vary: it takes kSoundFrame).
    const size_t whole = m.audio->frame_size > 0 ? static_cast<size_t>(m.audio->frame_size) : kSoundFrame;
    while (m.pending.size() >= whole * kMusicChannels) m.send_sound(whole);
  }
  ++m.frames;
}

void VideoWriter::finish() {
  Impl& m = *impl_;
  if (m.finished) throw std::logic_error("VideoWriter::finish: " + m.path + " is already finished");
  if (m.frames == 0) throw std::logic_error("VideoWriter::finish: no frames for " + m.path);
  m.finished = true;
  m.send(m.video, m.video_stream, nullptr);
  if (m.audio) {
    // The last, shorter frame: every encoder here takes one (AV_CODEC_CAP_SMALL_LAST_FRAME).
    if (!m.pending.empty()) m.send_sound(m.pending.size() / kMusicChannels);
    m.send(m.audio, m.audio_stream, nullptr);
  }
  m.check(av_write_trailer(m.mux), "the trailer");
  avio_flush(m.io);
  m.check(m.io->error, "the file");
  m.sink.files.commit();
}

}  // namespace mode13
