// The 3D view's text labels (rotor numbers, the ground's axes and ticks, the "move to" target):
// each group of them one mesh over a canvas atlas, redrawn only when a text changes.
import * as THREE from 'three';

/**
 * A set of text labels drawn in one draw call: the texts packed into one canvas texture, each a
 * quad at its anchor (in the parent's frame) kept the same size on screen whatever its distance
 * (the vertex shader offsets the projected anchor by the quad's corner in CSS pixels). The
 * texture is redrawn only when a text changes.
 */
export class LabelSet {
  // A label the view's edge cuts (not one out of view) slides back inside it, and one under the
  // caption (a box kept clear, "t = 1.23 s" at the top left) moves down below it.
  static vertex = `
    uniform vec2 viewport;
    uniform vec4 reserve;
    attribute vec2 corner;
    attribute vec4 box;
    varying vec2 vUv;
    void main() {
      vUv = uv;
      vec4 clip = projectionMatrix * modelViewMatrix * vec4(position, 1.0);
      vec2 shift = vec2(0.0);
      if (clip.w > 0.0) {
        vec2 p = (clip.xy / clip.w * 0.5 + 0.5) * viewport;
        float l = p.x + box.x, r = p.x + box.y, b = p.y + box.z, t = p.y + box.w;
        if (r > 0.0 && l < viewport.x) shift.x = max(0.0, 2.0 - l) - max(0.0, r - viewport.x + 2.0);
        if (t > 0.0 && b < viewport.y) shift.y = max(0.0, 2.0 - b) - max(0.0, t - viewport.y + 2.0);
        l += shift.x; r += shift.x; b += shift.y; t += shift.y;
        float below = viewport.y - reserve.w, above = viewport.y - reserve.y;
        if (r > reserve.x && l < reserve.z && t > below && b < above) shift.y += below - t;
      }
      clip.xy += (corner + shift) * 2.0 / viewport * clip.w;
      gl_Position = clip;
    }`;

  static fragment = `
    uniform sampler2D map;
    varying vec2 vUv;
    void main() {
      gl_FragColor = texture2D(map, vUv);
      if (gl_FragColor.a < 0.01) discard;
    }`;

  /**
   * viewport: a shared uniform {value: Vector2(css width, css height)}; reserve: one of a box the
   * labels keep clear of, {value: Vector4(left, top, right, bottom)} in css px from the top left.
   */
  constructor(viewport, reserve = { value: new THREE.Vector4(0, 0, 0, 0) }) {
    this.items = [];
    this.canvas = document.createElement('canvas');
    this.ctx = this.canvas.getContext('2d');
    this.texture = new THREE.CanvasTexture(this.canvas);
    this.texture.generateMipmaps = false;
    this.texture.minFilter = THREE.LinearFilter;
    this.material = new THREE.ShaderMaterial({
      uniforms: { viewport, reserve, map: { value: this.texture } },
      vertexShader: LabelSet.vertex, fragmentShader: LabelSet.fragment,
      transparent: true, depthTest: false, depthWrite: false,
    });
    this.mesh = new THREE.Mesh(new THREE.BufferGeometry(), this.material);
    this.mesh.frustumCulled = false;
    this.mesh.renderOrder = 10;
    this.dirty = true;
    this.uploaded = false;
  }

  /**
   * A label at anchor [x, y, z]: font size px, the anchor at fraction center = [cx, cy] of the
   * label's box (as a sprite's center: [0.5, 0] puts the label above the anchor). Returns its index.
   */
  add(anchor, { px = 13, bold = true, center = [0.5, 0.5] } = {}) {
    this.items.push({ anchor: anchor.slice(), px, font: `${bold ? '600 ' : ''}${2 * px}px system-ui, "DejaVu Sans", sans-serif`,
      center, text: '', fg: '#fff', bg: '', border: '', key: '' });
    this.dirty = true;
    return this.items.length - 1;
  }

  /** Text and style of label k: fg on a rounded bg ('' none) with an optional border colour. */
  set(k, text, { fg = '#f7fafc', bg = 'rgba(15, 23, 32, 0.82)', border = '' } = {}) {
    const it = this.items[k];
    const key = `${text}|${fg}|${bg}|${border}`;
    if (key === it.key) return;
    Object.assign(it, { text, fg, bg, border, key });
    this.dirty = true;
  }

  setAnchor(k, x, y, z) {
    const a = this.items[k].anchor;
    if (a[0] === x && a[1] === y && a[2] === z) return;
    a[0] = x; a[1] = y; a[2] = z;
    this.dirty = true;
  }

  /** Redraws the texture and the quads when something changed (call before rendering). */
  update() {
    if (!this.dirty) return;
    this.dirty = false;
    const S = 2, ctx = this.ctx, W = 512;
    // Measure and pack in rows of the atlas (CSS px; the canvas is S× that).
    let x = 0, y = 0, rowH = 0;
    const shown = this.items.filter((it) => it.text);
    for (const it of shown) {
      ctx.font = it.font;
      const bw = it.border ? 2 : 0, pad = Math.round(it.px * (it.bg ? 0.45 : 0.15));
      it.w = Math.ceil(ctx.measureText(it.text).width / S + 2 * pad + 2 * bw + 2);
      it.h = Math.ceil(it.px * 1.4 + 2 * bw + 2);
      if (x + it.w > W) { x = 0; y += rowH; rowH = 0; }
      it.ax = x; it.ay = y;
      x += it.w;
      rowH = Math.max(rowH, it.h);
    }
    const H = Math.max(1, y + rowH);
    if (this.canvas.width !== W * S || this.canvas.height !== H * S) {
      if (this.uploaded) this.texture.dispose();  // a texture's size is fixed once uploaded
      this.canvas.width = W * S;
      this.canvas.height = H * S;
    }
    ctx.clearRect(0, 0, W * S, H * S);
    const pos = [], corner = [], box = [], uv = [], index = [];
    for (const it of shown) {
      const bw = it.border ? 2 : 0;
      const x0 = it.ax * S, y0 = it.ay * S, w = it.w * S, h = it.h * S;
      if (it.bg) {
        ctx.beginPath();
        ctx.roundRect(x0 + S + bw * S / 2, y0 + S + bw * S / 2, w - 2 * S - bw * S, h - 2 * S - bw * S, 5 * S);
        ctx.fillStyle = it.bg;
        ctx.fill();
        if (it.border) {
          ctx.lineWidth = bw * S;
          ctx.strokeStyle = it.border;
          ctx.stroke();
        }
      }
      ctx.font = it.font;
      ctx.fillStyle = it.fg;
      ctx.textAlign = 'center';
      ctx.textBaseline = 'middle';
      ctx.fillText(it.text, x0 + w / 2, y0 + h / 2 + S);
      const n = pos.length / 3, [cx, cy] = it.center;
      const l = -cx * it.w, r = (1 - cx) * it.w, b = -cy * it.h, t = (1 - cy) * it.h;
      const u0 = it.ax / W, u1 = (it.ax + it.w) / W, v1 = 1 - it.ay / H, v0 = 1 - (it.ay + it.h) / H;
      for (const [ox, oy, u, v] of [[l, b, u0, v0], [r, b, u1, v0], [r, t, u1, v1], [l, t, u0, v1]]) {
        pos.push(...it.anchor);
        corner.push(ox, oy);
        box.push(l, r, b, t);
        uv.push(u, v);
      }
      index.push(n, n + 1, n + 2, n, n + 2, n + 3);
    }
    this.texture.needsUpdate = true;
    this.uploaded = true;
    const geo = new THREE.BufferGeometry();
    geo.setAttribute('position', new THREE.Float32BufferAttribute(pos, 3));
    geo.setAttribute('corner', new THREE.Float32BufferAttribute(corner, 2));
    geo.setAttribute('box', new THREE.Float32BufferAttribute(box, 4));
    geo.setAttribute('uv', new THREE.Float32BufferAttribute(uv, 2));
    geo.setIndex(index);
    this.mesh.geometry.dispose();
    this.mesh.geometry = geo;
  }

  dispose() {
    this.mesh.geometry.dispose();
    this.texture.dispose();
    this.material.dispose();
  }
}

/** A new label set of view v under parent (a group or the scene), updated with the view's others. */
export function labelsIn(v, parent) {
  const set = new LabelSet(v.viewport, v.reserve);
  parent.add(set.mesh);
  v.labelSets.push(set);
  return set;
}
