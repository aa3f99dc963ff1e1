// The command layout read from /api/schema: the JSON Schema (draft 2020-12) that the
// server generates from console.proto. Every boolean member of ConsoleCommand's oneof is
// a button, every message member a form of its numeric fields, and a member whose
// message has a `text` string is the log's comment box. Nothing here names a command.
import { withToken } from './token.js';
import { unitFromName } from './units.js';

export async function fetchSchema() {
  const response = await fetch(withToken('/api/schema'), { cache: 'no-store' });
  if (!response.ok) {
    throw new Error(`/api/schema: HTTP ${response.status}`);
  }
  return response.json();
}

function resolve(schema, node) {
  let current = node;
  for (let depth = 0; current && current.$ref && depth < 16; depth += 1) {
    const prefix = '#/$defs/';
    if (!current.$ref.startsWith(prefix)) {
      throw new Error(`/api/schema: unsupported $ref ${current.$ref}`);
    }
    current = schema.$defs[current.$ref.slice(prefix.length)];
  }
  return current || {};
}

function hasType(node, type) {
  const t = node && node.type;
  return Array.isArray(t) ? t.includes(type) : t === type;
}

function isNumeric(node) {
  return hasType(node, 'number') || hasType(node, 'integer');
}

function describeField(schema, name, node) {
  const resolved = resolve(schema, node);
  const unit = resolved['x-unit'] || node['x-unit'] || unitFromName(name);
  if (isNumeric(resolved)) {
    return { name, kind: 'number', unit };
  }
  if (hasType(resolved, 'object') && resolved.additionalProperties &&
      isNumeric(resolve(schema, resolved.additionalProperties))) {
    return { name, kind: 'map', unit: resolved.additionalProperties['x-unit'] || unit };
  }
  if (hasType(resolved, 'string')) {
    return { name, kind: 'string', unit: '' };
  }
  return null;
}

// -> { buttons: [member], forms: [{ member, title, fields: [{name, kind, unit}] }],
//      comment: { member, fields } | null }
export function commandLayout(schema) {
  const root = schema['x-root'] || {};
  const commandDef = schema.$defs[root.command];
  if (!commandDef) {
    throw new Error(`/api/schema: x-root.command ${root.command} is not in $defs`);
  }
  const members = Object.values(commandDef['x-oneof'] || {}).flat();
  const layout = { buttons: [], forms: [], comment: null };
  for (const member of members) {
    const node = commandDef.properties[member];
    const def = resolve(schema, node);
    if (hasType(def, 'boolean')) {
      layout.buttons.push(member);
      continue;
    }
    if (!hasType(def, 'object') || !def.properties) {
      continue;
    }
    const fields = Object.entries(def.properties)
      .map(([name, fieldNode]) => describeField(schema, name, fieldNode))
      .filter(Boolean);
    const form = { member, title: def.title || member, fields };
    if (fields.some((f) => f.kind === 'string' && f.name === 'text')) {
      layout.comment = form;
    } else if (fields.some((f) => f.kind !== 'string')) {
      layout.forms.push(form);
    }
  }
  return layout;
}

// The names of a map field's entries: the vehicle's thrusters for thruster_command, its
// fins for fin_angle_rad (the Hello list whose singular starts the field's name).
export function mapKeys(fieldName, vehicle) {
  const lists = Object.entries(vehicle || {}).filter(([, v]) => Array.isArray(v) &&
      v.every((x) => typeof x === 'string'));
  for (const [listName, names] of lists) {
    const singular = listName.replace(/s$/, '');
    if (singular && fieldName.startsWith(singular) && !listName.endsWith('_units')) {
      const unitsList = vehicle[`${singular}_units`];
      return names.map((n, i) => ({ name: n, unit: unitsList ? unitsList[i] || '' : '' }));
    }
  }
  return [];
}

export function humanize(name) {
  return String(name).replace(/_/g, ' ');
}
