#include "video/footage.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libswscale/swscale.h>
}

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

namespace cohesim::video {

struct Footage::Impl {
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVPacket* packet = nullptr;
  AVFrame* decoded = nullptr;
  SwsContext* sws = nullptr;
  int stream = -1;
  AVRational time_base{1, 1};
  int64_t start_pts = 0;
  double fps = 0.0;
  bool draining = false, finished = false;
  int64_t skip_until = -1;     // after a seek: drop frames before this index
  int64_t furthest = -1;       // the highest frame index decoded so far
  bool length_stated = false;  // the container states the stream's length (not an estimate from the bitrate)
  // swscale's SIMD writes whole vectors: rows 3 × width bytes long (width not a multiple of 16 or so) overrun
  // the row and the last one the buffer. It scales into rows padded to 64 bytes, then copies them out.
  std::vector<uint8_t> padded;

  ~Impl() {
    sws_freeContext(sws);
    av_frame_free(&decoded);
    av_packet_free(&packet);
    avcodec_free_context(&codec);
    avformat_close_input(&format);
  }
  double seconds(int64_t pts) const { return double(pts - start_pts) * av_q2d(time_base); }
  int64_t index_of(int64_t pts) const { return std::llround(seconds(pts) * fps); }
};

namespace {

std::string av_error(int code) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {0};
  av_strerror(code, buf, sizeof buf);
  return buf;
}

}  // namespace

Footage::Footage(const std::string& path) : impl_(std::make_unique<Impl>()), path_(path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw FootageError(path + ": no such file");
  if (std::filesystem::file_size(path, ec) == 0) throw FootageError(path + ": empty file (0 bytes)");
  av_log_set_level(AV_LOG_QUIET);
  Impl& m = *impl_;
  if (int e = avformat_open_input(&m.format, path.c_str(), nullptr, nullptr); e < 0)
    throw FootageError(path + ": not a video FFmpeg can read (" + av_error(e) + ")");
  if (int e = avformat_find_stream_info(m.format, nullptr); e < 0)
    throw FootageError(path + ": cannot read its streams (" + av_error(e) + "); truncated or corrupt?");
  const AVCodec* decoder = nullptr;
  m.stream = av_find_best_stream(m.format, AVMEDIA_TYPE_VIDEO, -1, -1, &decoder, 0);
  if (m.stream < 0) throw FootageError(path + ": holds no video stream");
  AVStream* s = m.format->streams[m.stream];
  if (!decoder)
    throw FootageError(path + ": no decoder for its video codec (" +
                       std::string(avcodec_get_name(s->codecpar->codec_id)) + ")");
  m.codec = avcodec_alloc_context3(decoder);
  avcodec_parameters_to_context(m.codec, s->codecpar);
  if (int e = avcodec_open2(m.codec, decoder, nullptr); e < 0)
    throw FootageError(path + ": cannot open its decoder (" + av_error(e) + ")");
  if (m.codec->width <= 0 || m.codec->height <= 0) throw FootageError(path + ": video stream without a frame size");
  m.packet = av_packet_alloc();
  m.decoded = av_frame_alloc();
  m.time_base = s->time_base;
  m.start_pts = s->start_time == AV_NOPTS_VALUE ? 0 : s->start_time;
  const AVRational rate = s->avg_frame_rate.num ? s->avg_frame_rate : s->r_frame_rate;
  m.fps = rate.num && rate.den ? av_q2d(rate) : 0.0;
  if (!(m.fps > 0)) throw FootageError(path + ": video stream without a frame rate");
  info_.width = m.codec->width, info_.height = m.codec->height, info_.fps = m.fps;
  info_.frames = s->nb_frames;
  info_.duration = s->duration != AV_NOPTS_VALUE ? double(s->duration) * av_q2d(s->time_base)
                                                 : double(m.format->duration) / AV_TIME_BASE;
  if (info_.frames == 0 && info_.duration > 0) info_.frames = std::llround(info_.duration * m.fps);
  info_.codec = avcodec_get_name(s->codecpar->codec_id);
  m.length_stated = info_.frames > 0 && m.format->duration_estimation_method != AVFMT_DURATION_FROM_BITRATE;
  // A still image is not a clip: FFmpeg opens one as a one-frame stream (image2, png_pipe, jpeg_pipe, ...).
  const std::string demuxer = m.format->iformat->name;
  if (demuxer == "image2" || (demuxer.size() > 5 && demuxer.compare(demuxer.size() - 5, 5, "_pipe") == 0))
    throw FootageError(path + ": a still image (" + info_.codec + "), not a video clip");
  if (info_.frames == 1) throw FootageError(path + ": a single frame, not a video clip");
}

Footage::~Footage() = default;

bool Footage::next(Frame& out) {
  Impl& m = *impl_;
  while (!m.finished) {
    int e = avcodec_receive_frame(m.codec, m.decoded);
    if (e == 0) {
      const int64_t pts =
          m.decoded->best_effort_timestamp != AV_NOPTS_VALUE ? m.decoded->best_effort_timestamp : m.decoded->pts;
      const int64_t index = m.index_of(pts);
      m.furthest = std::max(m.furthest, index);
      if (index < m.skip_until) continue;
      m.skip_until = -1;
      const int w = m.decoded->width, h = m.decoded->height;
      m.sws = sws_getCachedContext(m.sws, w, h, AVPixelFormat(m.decoded->format), w, h, AV_PIX_FMT_RGB24, SWS_BILINEAR,
                                   nullptr, nullptr, nullptr);
      out.width = w, out.height = h, out.time = m.seconds(pts), out.index = index;
      const size_t row = size_t(w) * 3, padded_row = (row + 63) / 64 * 64;
      m.padded.resize(padded_row * size_t(h) + 64);
      uint8_t* dst[1] = {m.padded.data()};
      const int stride[1] = {int(padded_row)};
      sws_scale(m.sws, m.decoded->data, m.decoded->linesize, 0, h, dst, stride);
      out.rgb.resize(row * size_t(h));
      for (int y = 0; y < h; ++y)
        std::copy_n(m.padded.data() + size_t(y) * padded_row, row, out.rgb.data() + size_t(y) * row);
      return true;
    }
    if (e == AVERROR_EOF) {
      m.finished = true;
      check_length();
      break;
    }
    if (e != AVERROR(EAGAIN)) throw FootageError(path_ + ": corrupt video data (" + av_error(e) + ")");
    // The decoder wants more input.
    if (m.draining) continue;
    e = av_read_frame(m.format, m.packet);
    if (e == AVERROR_EOF) {
      avcodec_send_packet(m.codec, nullptr);  // flush the frames the decoder still holds
      m.draining = true;
      continue;
    }
    if (e < 0) throw FootageError(path_ + ": cannot read (" + av_error(e) + "); truncated or corrupt?");
    if (m.packet->stream_index == m.stream) {
      e = avcodec_send_packet(m.codec, m.packet);
      if (e < 0 && e != AVERROR(EAGAIN) && e != AVERROR_INVALIDDATA)
        throw FootageError(path_ + ": corrupt video data (" + av_error(e) + ")");
    }
    av_packet_unref(m.packet);
  }
  return false;
}

void Footage::check_length() const {
  // The stream must reach the length its container states, to within kLengthTolerance frames: a shorter one
  // was cut off (a partial download or copy) or lost its end.
  const Impl& m = *impl_;
  const int64_t decoded = m.furthest + 1;
  if (m.length_stated && decoded + kLengthTolerance < info_.frames) {
    char text[160];
    std::snprintf(text, sizeof text,
                  ": its frames end after %lld of the %lld its container states (%.2f of %.2f s): "
                  "truncated or damaged",
                  (long long)decoded, (long long)info_.frames, double(decoded) / m.fps, double(info_.frames) / m.fps);
    throw FootageError(path_ + text);
  }
  if (decoded == 1) throw FootageError(path_ + ": a single frame, not a video clip");
}

bool Footage::seek(int64_t index) {
  Impl& m = *impl_;
  if (index < 0 || (info_.frames > 0 && index >= info_.frames)) return false;
  const int64_t target = m.start_pts + std::llround(double(index) / m.fps / av_q2d(m.time_base));
  if (av_seek_frame(m.format, m.stream, target, AVSEEK_FLAG_BACKWARD) < 0) return false;
  avcodec_flush_buffers(m.codec);
  m.draining = false, m.finished = false;
  m.skip_until = index;
  return true;
}

}  // namespace cohesim::video
