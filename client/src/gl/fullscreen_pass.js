// "fullscreen" passes: one triangle over the viewport (edge map, ground, tones, fog, compose).
import { Pass } from './pass.js';
import { drawFullscreenTriangle } from './fullscreen_triangle.js';

export class FullscreenPass extends Pass {
  render(frame) {
    if (!this.begin(frame)) return;
    drawFullscreenTriangle(this.gl);
  }
}
