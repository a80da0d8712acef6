// Render targets of passes.json "targets", all the viewport's size, re-created on resize.
const FORMATS = {
  RGBA8: ['RGBA8', false],
  RGBA16F: ['RGBA16F', false],
  RGBA32F: ['RGBA32F', false],
  R32F: ['R32F', false],
  R16F: ['R16F', false],
  RG32UI: ['RG32UI', true],
  R32UI: ['R32UI', true],
  DEPTH24_STENCIL8: ['DEPTH24_STENCIL8', false],
};

export class Targets {
  constructor(gl, descs) {
    this.gl = gl;
    this.descs = descs;
    this.textures = new Map();
    for (const [name, d] of Object.entries(descs)) {
      if (!(d.format in FORMATS)) throw new Error(`passes.json: targets.${name}: unsupported format ${d.format}`);
      if ((d.size ?? 'viewport') !== 'viewport') throw new Error(`passes.json: targets.${name}: only size "viewport" is supported`);
    }
    this.width = 0;
    this.height = 0;
  }

  isInteger(name) { return FORMATS[this.descs[name].format][1]; }

  texture(name) {
    const t = this.textures.get(name);
    if (!t) throw new Error(`target ${name} does not exist`);
    return t;
  }

  // Returns true when the targets were re-created.
  setSize(width, height) {
    if (width === this.width && height === this.height) return false;
    const gl = this.gl;
    for (const t of this.textures.values()) gl.deleteTexture(t);
    this.textures.clear();
    for (const [name, d] of Object.entries(this.descs)) {
      const t = gl.createTexture();
      gl.bindTexture(gl.TEXTURE_2D, t);
      gl.texStorage2D(gl.TEXTURE_2D, 1, gl[FORMATS[d.format][0]], width, height);
      // texelFetch only; NEAREST keeps non-filterable formats complete.
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
      this.textures.set(name, t);
    }
    gl.bindTexture(gl.TEXTURE_2D, null);
    this.width = width;
    this.height = height;
    return true;
  }

  dispose() {
    for (const t of this.textures.values()) this.gl.deleteTexture(t);
    this.textures.clear();
  }
}
