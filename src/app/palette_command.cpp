// `mode13 palette make | convert | show | check | from-obj`: ramp specs to palettes, palettes between
// formats, swatches, validation. Every command reads any palette source (.gpl, .pal, or a
// .toml ramp spec); a bad file is exit status 1 with file:line.
#include <iostream>
#include <memory>

#include "../platform/swatch.hpp"
#include "commands.hpp"
#include "mode13/files.hpp"
#include "mode13/image_io.hpp"
#include "mode13/materials.hpp"
#include "mode13/obj.hpp"
#include "mode13/ramp_spec.hpp"

namespace mode13::app {
namespace {

bool ends_with(const std::string& s, const char* suffix) { return s.ends_with(suffix); }

CLI::Validator extension_check(std::vector<std::string> allowed) {
  return CLI::Validator(
      [allowed](std::string& path) {
        for (const auto& e : allowed)
          if (path.ends_with(e)) return std::string{};
        std::string list;
        for (const auto& e : allowed) list += (list.empty() ? "" : " or ") + e;
        return "expected a file name ending in " + list + ", got '" + path + "'";
      },
      "");
}

// Writes `path` as .gpl, .pal or (a spec: the source's own spec, or its colours as
// `shades` ramps) .toml.
void write_any(const std::string& in, const std::string& path) {
  if (ends_with(path, ".toml")) {
    const std::string text = read_file(in);
    const RampSpec spec = is_ramp_spec(text, in) ? parse_ramp_spec(text, in)
                                                 : spec_from_palette(parse_palette(text, in));
    write_file_atomically(path, format_ramp_spec(spec));
  } else {
    write_palette(load_palette(in), path);
  }
}

}  // namespace

Command add_palette_command(CLI::App& app) {
  struct State {
    std::string in, out, preview;
  };
  auto st = std::make_shared<State>();
  CLI::App* c = app.add_subcommand("palette", "ramp specs, palette files, swatches (make, convert, show, check)");
  c->require_subcommand(1);

  CLI::App* make = c->add_subcommand("make", "build a palette from a ramp spec (.toml)");
  make->add_option("SPEC", st->in, "ramp spec (.toml; a .gpl or .pal is read too)")->required()->check(not_empty());
  make->add_option("--out", st->out, "palette to write: .gpl (GIMP) or .pal (JASC-PAL)")
      ->required()->check(not_empty())->check(extension_check({".gpl", ".pal"}));
  make->add_option("--preview", st->preview, "also draw its swatch to this PNG")->check(not_empty());

  CLI::App* convert = c->add_subcommand("convert", "convert between .gpl, .pal and .toml (a spec)");
  convert->add_option("IN", st->in, "palette or ramp spec to read")->required()->check(not_empty());
  convert->add_option("OUT", st->out, "file to write: .gpl, .pal or .toml")
      ->required()->check(not_empty())->check(extension_check({".gpl", ".pal", ".toml"}));

  CLI::App* show = c->add_subcommand("show", "draw a palette's 16x16 swatch with ramp names");
  show->add_option("PAL", st->in, "palette or ramp spec")->required()->check(not_empty());
  show->add_option("--out", st->out, "swatch PNG to write")->required()->check(not_empty());

  CLI::App* check = c->add_subcommand("check", "validate a palette or ramp spec (exit 1 with file:line)");
  check->add_option("PAL", st->in, "palette or ramp spec")->required()->check(not_empty());

  CLI::App* from_obj = c->add_subcommand("from-obj", "a ramp spec with one ramp per material of an OBJ file");
  from_obj->add_option("MODEL", st->in, "OBJ file whose materials (mtllib, usemtl, Kd) to use")
      ->required()->check(not_empty());
  from_obj->add_option("--out", st->out, "ramp spec to write (.toml)")
      ->required()->check(not_empty())->check(extension_check({".toml"}));

  return [st, make, convert, show, check, from_obj] {
    return run_reporting("palette", [&] {
      if (make->parsed()) {
        // The palette and its preview together, or neither.
        const Palette palette = load_palette(st->in);
        OutputFiles outputs;
        outputs.add(st->out, ends_with(st->out, ".pal") ? format_jasc(palette) : format_gpl(palette));
        if (!st->preview.empty()) {
          const platform::RgbImage swatch = platform::render_swatch(palette);
          outputs.add(st->preview, encode_png_rgb(swatch.rgb.data(), swatch.width, swatch.height));
        }
        outputs.commit();
        std::cout << "wrote " << st->out << '\n';
        if (!st->preview.empty()) std::cout << "wrote " << st->preview << '\n';
      } else if (convert->parsed()) {
        write_any(st->in, st->out);
        std::cout << "wrote " << st->out << '\n';
      } else if (show->parsed()) {
        platform::write_swatch_png(st->out, load_palette(st->in));
        std::cout << "wrote " << st->out << '\n';
      } else if (from_obj->parsed()) {
        Warnings warnings, merged;
        const MeshData mesh = load_obj(st->in, warnings);
        print_warnings(warnings);
        const RampSpec spec = spec_from_materials(mesh, merged);
        print_warnings(merged);
        write_file_atomically(st->out, format_ramp_spec(spec));
        std::cout << "wrote " << st->out << '\n';
      } else if (check->parsed()) {
        const Palette palette = load_palette(st->in);
        std::string names;
        for (const std::string& name : palette.ramp_names) names += (names.empty() ? "" : ", ") + name;
        std::cout << st->in << ": ok, 256 colours in 16 ramps: " << names << '\n';
      }
      return kExitOk;
    });
  };
}

}  // namespace mode13::app
