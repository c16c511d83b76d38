// Decodes a GIF with giflib and prints "WIDTHxHEIGHT FRAMES COLOURS": how the package tests
// check that a program's GIF is whole. COLOURS counts the distinct indices of the last frame.
// Exits 1 when giflib cannot decode the file.
#include <gif_lib.h>

#include <cstdio>
#include <set>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  int error = 0;
  GifFileType* gif = DGifOpenFileName(argv[1], &error);
  if (!gif || DGifSlurp(gif) != GIF_OK) {
    std::fprintf(stderr, "%s: not a GIF giflib decodes: %s\n", argv[1], GifErrorString(gif ? gif->Error : error));
    return 1;
  }
  std::set<int> colours;
  if (gif->ImageCount > 0) {
    const SavedImage& last = gif->SavedImages[gif->ImageCount - 1];
    const long pixels = static_cast<long>(last.ImageDesc.Width) * last.ImageDesc.Height;
    for (long p = 0; p < pixels; ++p) colours.insert(last.RasterBits[p]);
  }
  std::printf("%dx%d %d %zu\n", gif->SWidth, gif->SHeight, gif->ImageCount, colours.size());
  DGifCloseFile(gif, &error);
  return 0;
}
