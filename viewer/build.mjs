// Builds the viewer into one page template: three.js, uPlot and src/ bundled by esbuild into a
// single inline script and style, with the slot <!--RAMENO-MOTION--> where `rameno view`
// puts the motion. Offline: everything comes from node_modules.
//   node build.mjs --modules <node_modules folder> --out <folder>
import { createRequire } from 'node:module';
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const arg = (name, fallback) => {
  const i = process.argv.indexOf(name);
  return i > 0 && i + 1 < process.argv.length ? process.argv[i + 1] : fallback;
};
const modules = path.resolve(arg('--modules', path.join(here, 'node_modules')));
const out = path.resolve(arg('--out', path.join(here, 'dist')));
const require = createRequire(path.join(modules, 'noop.js'));
const esbuild = await import(pathToFileURL(require.resolve('esbuild')).href);

const result = await esbuild.build({
  entryPoints: [path.join(here, 'src', 'main.js')],
  bundle: true,
  minify: true,
  format: 'iife',
  target: ['es2020'],
  nodePaths: [modules],
  outdir: out,
  write: false,
  legalComments: 'eof',
  logLevel: 'warning',
});
// The page carries the licences of the libraries it embeds (both MIT: their notices must travel
// with every copy).
const notices = ['three', 'uplot']
  .map((name) => {
    const dir = path.join(modules, name);
    const { version, license } = JSON.parse(readFileSync(path.join(dir, 'package.json'), 'utf8'));
    const text = readFileSync(path.join(dir, 'LICENSE'), 'utf8').replaceAll('*/', '* /');
    return `${name} ${version} (${license}):\n${text.trim()}`;
  })
  .join('\n\n');
const js = `/*! rameno viewer. Embedded libraries and their licences:\n\n${notices}\n*/\n` +
  result.outputFiles.find((f) => f.path.endsWith('.js')).text;
const css = result.outputFiles.find((f) => f.path.endsWith('.css')).text;
const template = readFileSync(path.join(here, 'src', 'template.html'), 'utf8');
if (js.includes('<!--RAMENO-MOTION-->') || js.includes('</script')) throw new Error('the bundle holds text that would break the page');
const page = template
  .replace('/*RAMENO-STYLE*/', () => css)
  .replace('/*RAMENO-SCRIPT*/', () => js);
mkdirSync(out, { recursive: true });
writeFileSync(path.join(out, 'view.template.html'), page);
console.log(`viewer: wrote ${path.join(out, 'view.template.html')} (${(page.length / 1024).toFixed(0)} KiB)`);
