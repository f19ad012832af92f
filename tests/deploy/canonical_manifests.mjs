// Prints multi-document Kubernetes YAML (stdin) in a canonical form, so that two renders of
// the same overlay can be compared as data: one JSON document per line, object keys sorted,
// documents sorted by kind and name. Different kustomize versions indent lists and order
// keys differently; the manifests they describe must still be the same.
//
//   kubectl kustomize deploy/k8s/overlays/cpu | node tests/deploy/canonical_manifests.mjs
// Exit status 1 on a YAML error or an empty input.
import { createRequire } from 'node:module';

// The project's Node packages live in web/node_modules (scripts/install-deps.sh).
const require = createRequire(new URL('../../web/package.json', import.meta.url));
const { parseAllDocuments } = require('yaml');

function sortedKeys(value) {
  if (Array.isArray(value)) return value.map(sortedKeys);
  if (value === null || typeof value !== 'object') return value;
  const out = {};
  for (const key of Object.keys(value).sort()) out[key] = sortedKeys(value[key]);
  return out;
}

const chunks = [];
for await (const c of process.stdin) chunks.push(c);
const lines = [];
for (const doc of parseAllDocuments(Buffer.concat(chunks).toString('utf8'))) {
  if (doc.errors.length) {
    console.error(`YAML error: ${doc.errors[0].message}`);
    process.exit(1);
  }
  const object = doc.toJS();
  if (object === null) continue;
  lines.push({ key: `${object.kind} ${object.metadata?.name}`, json: JSON.stringify(sortedKeys(object)) });
}
if (lines.length === 0) {
  console.error('no documents');
  process.exit(1);
}
lines.sort((a, b) => (a.key < b.key ? -1 : a.key > b.key ? 1 : 0));
for (const line of lines) console.log(line.json);
