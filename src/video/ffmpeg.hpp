#pragma once
// ffmpeg.hpp — ffmpeg's libraries (libavformat, libavcodec, libavutil, libswscale), opened
// when the first video is written rather than when the program starts: linked, their 150
// shared libraries cost every run of mode13 about 45 ms before main (a one-frame render
// took 75 ms where it took 21). Included by video.cpp after ffmpeg's own headers: each
// function video.cpp calls is then a call through calls(), which dlopens the libraries of
// the major versions it was built against, once (IoError naming the one missing).
extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/channel_layout.h>
#include <libavutil/opt.h>
#include <libavutil/pixdesc.h>
#include <libswscale/swscale.h>
}

namespace mode13::ffmpeg {

// LIBRARY, FUNCTION: the functions video.cpp calls, by the library that has them.
#define MODE13_FFMPEG_CALLS(X) \
  X(avformat, av_interleaved_write_frame) \
  X(avformat, av_write_trailer) \
  X(avformat, avformat_alloc_output_context2) \
  X(avformat, avformat_free_context) \
  X(avformat, avformat_new_stream) \
  X(avformat, avformat_write_header) \
  X(avformat, avio_alloc_context) \
  X(avformat, avio_context_free) \
  X(avformat, avio_flush) \
  X(avcodec, av_packet_alloc) \
  X(avcodec, av_packet_free) \
  X(avcodec, av_packet_rescale_ts) \
  X(avcodec, avcodec_alloc_context3) \
  X(avcodec, avcodec_find_encoder_by_name) \
  X(avcodec, avcodec_free_context) \
  X(avcodec, avcodec_open2) \
  X(avcodec, avcodec_parameters_from_context) \
  X(avcodec, avcodec_receive_packet) \
  X(avcodec, avcodec_send_frame) \
  X(avutil, av_channel_layout_copy) \
  X(avutil, av_channel_layout_default) \
  X(avutil, av_dict_free) \
  X(avutil, av_dict_parse_string) \
  X(avutil, av_frame_alloc) \
  X(avutil, av_frame_free) \
  X(avutil, av_frame_get_buffer) \
  X(avutil, av_frame_make_writable) \
  X(avutil, av_frame_unref) \
  X(avutil, av_free) \
  X(avutil, av_freep) \
  X(avutil, av_get_pix_fmt_name) \
  X(avutil, av_log_get_level) \
  X(avutil, av_log_set_level) \
  X(avutil, av_malloc) \
  X(avutil, av_strerror) \
  X(swscale, sws_freeContext) \
  X(swscale, sws_getCoefficients) \
  X(swscale, sws_getContext) \
  X(swscale, sws_scale) \
  X(swscale, sws_setColorspaceDetails)

struct Calls {
#define MODE13_FFMPEG_POINTER(library, name) decltype(&::name) name = nullptr;
  MODE13_FFMPEG_CALLS(MODE13_FFMPEG_POINTER)
#undef MODE13_FFMPEG_POINTER
};

// The functions, the libraries opened at the first call (thread-safe); IoError when one
// cannot be opened or lacks a function.
const Calls& calls();

}  // namespace mode13::ffmpeg

#ifndef MODE13_FFMPEG_IMPLEMENTATION
#define av_interleaved_write_frame (::mode13::ffmpeg::calls().av_interleaved_write_frame)
#define av_write_trailer (::mode13::ffmpeg::calls().av_write_trailer)
#define avformat_alloc_output_context2 (::mode13::ffmpeg::calls().avformat_alloc_output_context2)
#define avformat_free_context (::mode13::ffmpeg::calls().avformat_free_context)
#define avformat_new_stream (::mode13::ffmpeg::calls().avformat_new_stream)
#define avformat_write_header (::mode13::ffmpeg::calls().avformat_write_header)
#define avio_alloc_context (::mode13::ffmpeg::calls().avio_alloc_context)
#define avio_context_free (::mode13::ffmpeg::calls().avio_context_free)
#define avio_flush (::mode13::ffmpeg::calls().avio_flush)
#define av_packet_alloc (::mode13::ffmpeg::calls().av_packet_alloc)
#define av_packet_free (::mode13::ffmpeg::calls().av_packet_free)
#define av_packet_rescale_ts (::mode13::ffmpeg::calls().av_packet_rescale_ts)
#define avcodec_alloc_context3 (::mode13::ffmpeg::calls().avcodec_alloc_context3)
#define avcodec_find_encoder_by_name (::mode13::ffmpeg::calls().avcodec_find_encoder_by_name)
#define avcodec_free_context (::mode13::ffmpeg::calls().avcodec_free_context)
#define avcodec_open2 (::mode13::ffmpeg::calls().avcodec_open2)
#define avcodec_parameters_from_context (::mode13::ffmpeg::calls().avcodec_parameters_from_context)
#define avcodec_receive_packet (::mode13::ffmpeg::calls().avcodec_receive_packet)
#define avcodec_send_frame (::mode13::ffmpeg::calls().avcodec_send_frame)
#define av_channel_layout_copy (::mode13::ffmpeg::calls().av_channel_layout_copy)
#define av_channel_layout_default (::mode13::ffmpeg::calls().av_channel_layout_default)
#define av_dict_free (::mode13::ffmpeg::calls().av_dict_free)
#define av_dict_parse_string (::mode13::ffmpeg::calls().av_dict_parse_string)
#define av_frame_alloc (::mode13::ffmpeg::calls().av_frame_alloc)
#define av_frame_free (::mode13::ffmpeg::calls().av_frame_free)
#define av_frame_get_buffer (::mode13::ffmpeg::calls().av_frame_get_buffer)
#define av_frame_make_writable (::mode13::ffmpeg::calls().av_frame_make_writable)
#define av_frame_unref (::mode13::ffmpeg::calls().av_frame_unref)
#define av_free (::mode13::ffmpeg::calls().av_free)
#define av_freep (::mode13::ffmpeg::calls().av_freep)
#define av_get_pix_fmt_name (::mode13::ffmpeg::calls().av_get_pix_fmt_name)
#define av_log_get_level (::mode13::ffmpeg::calls().av_log_get_level)
#define av_log_set_level (::mode13::ffmpeg::calls().av_log_set_level)
#define av_malloc (::mode13::ffmpeg::calls().av_malloc)
#define av_strerror (::mode13::ffmpeg::calls().av_strerror)
#define sws_freeContext (::mode13::ffmpeg::calls().sws_freeContext)
#define sws_getCoefficients (::mode13::ffmpeg::calls().sws_getCoefficients)
#define sws_getContext (::mode13::ffmpeg::calls().sws_getContext)
#define sws_scale (::mode13::ffmpeg::calls().sws_scale)
#define sws_setColorspaceDetails (::mode13::ffmpeg::calls().sws_setColorspaceDetails)
#endif
