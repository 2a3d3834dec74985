#!/usr/bin/env node
// Decodes a PNG with pngjs (an independent decoder, not libpng) and prints what the C++ tests
// compare, as one JSON object:
//   {"width", "height", "colorType", "bitDepth", "alphaMin", "fnv1a", "pixels": [[r, g, b], ...]}
// fnv1a is FNV-1a (32-bit) over the RGB bytes, row-major without alpha; `pixels` are the pixels at
// the "x,y" arguments after the file name, in order.
// Usage: node check_png.js FILE [x,y ...]   Exit status 1 with a message on stderr when FILE is
// not a valid PNG.
'use strict';
const fs = require('fs');
const { PNG } = require('pngjs');

function main(argv) {
  if (argv.length < 1) {
    process.stderr.write('usage: node check_png.js FILE [x,y ...]\n');
    return 2;
  }
  let png;
  try {
    png = PNG.sync.read(fs.readFileSync(argv[0]));
  } catch (e) {
    process.stderr.write(`${argv[0]}: ${e.message}\n`);
    return 1;
  }
  const { width, height, data } = png;
  let hash = 0x811c9dc5;
  let alphaMin = 255;
  for (let i = 0; i < width * height; ++i) {
    for (let k = 0; k < 3; ++k) {
      hash ^= data[4 * i + k];
      hash = Math.imul(hash, 0x01000193) >>> 0;
    }
    alphaMin = Math.min(alphaMin, data[4 * i + 3]);
  }
  const pixels = argv.slice(1).map((arg) => {
    const [x, y] = arg.split(',').map(Number);
    if (!(Number.isInteger(x) && Number.isInteger(y) && x >= 0 && y >= 0 && x < width && y < height)) {
      throw new Error(`pixel '${arg}' outside ${width}x${height}`);
    }
    const i = 4 * (y * width + x);
    return [data[i], data[i + 1], data[i + 2]];
  });
  process.stdout.write(JSON.stringify({
    width, height, colorType: png.colorType, bitDepth: png.depth, alphaMin, fnv1a: hash, pixels,
  }) + '\n');
  return 0;
}

process.exitCode = main(process.argv.slice(2));
