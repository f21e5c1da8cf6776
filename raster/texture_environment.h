// Texture environment: GL_MODULATE, GL_REPLACE and GL_DECAL for an RGBA texture
// (GL 2.1 section 3.8.13, table 3.22), in the float operations of Mesa's fixed-function
// fragment program (ff_fragment_shader: DECAL is its INTERPOLATE combine,
// Ct * At + Cf * (1 - At), products unfused).
//
// Contract: fragment is the incoming (primary) colour Cf, texel the sampler's result Ct,
// both RGBA floats; out receives the textured colour, not yet clamped or converted.
#ifndef FFRASTER_RASTER_TEXTURE_ENVIRONMENT_H
#define FFRASTER_RASTER_TEXTURE_ENVIRONMENT_H

namespace ffraster {

enum class TextureEnvMode { Modulate, Replace, Decal };

inline void applyTextureEnvironment(TextureEnvMode mode, const float fragment[4],
                                    const float texel[4], float out[4]) {
  switch (mode) {
    case TextureEnvMode::Modulate:
      for (int c = 0; c < 4; ++c) out[c] = texel[c] * fragment[c];
      return;
    case TextureEnvMode::Replace:
      for (int c = 0; c < 4; ++c) out[c] = texel[c];
      return;
    case TextureEnvMode::Decal: {
      const float one_minus_alpha = 1.0f - texel[3];
      for (int c = 0; c < 3; ++c) out[c] = texel[c] * texel[3] + fragment[c] * one_minus_alpha;
      out[3] = fragment[3];
      return;
    }
  }
}

}  // namespace ffraster

#endif  // FFRASTER_RASTER_TEXTURE_ENVIRONMENT_H
