% check_mat(dir, kind): the run.mat of the antsm run in dir, loaded by Octave, holds what the
% run's text outputs hold (sil/report/mat_file.hpp):
%   ts        every column of timeseries.csv, bit for bit: the CSV prints each double in its
%             shortest form that reads back exactly (csv_table.cpp, std::to_chars), so the
%             tolerance is zero (NaN matches NaN);
%   columns   the CSV header, in order, one per field of ts;
%   units     timeseries.schema.json's unit of each column, by its mat_field;
%   summary   a few figures of summary.json, within 4 eps relative (jsondecode's number
%             parser is not correctly rounded for 17 significant digits);
%   scenario  name, seed and kind.
% Any difference is an error (Octave exits non-zero).
function check_mat(dir, kind)
  m = load(fullfile(dir, 'run.mat'));
  for v = {'ts', 'units', 'descriptions', 'columns', 'summary', 'scenario'}
    if !isfield(m, v{1})
      error('check_mat: %s/run.mat has no variable %s', dir, v{1});
    end
  end
  [header, data] = read_csv(fullfile(dir, 'timeseries.csv'));
  check_columns(dir, m, header, data);
  check_units(dir, m, header);
  check_summary(dir, m, kind);
  printf('check_mat: %s: %d columns x %d rows, units and summary match (%s)\n', dir, ...
         numel(header), rows(data), kind);
end

function [header, data] = read_csv(file)
  text = strtrim(fileread(file));
  lines = strsplit(text, "\n");
  header = strsplit(lines{1}, ',');
  cells = strsplit(strjoin(lines(2:end), ','), ',');
  if numel(cells) != numel(header) * (numel(lines) - 1)
    error('check_mat: %s: %d values for %d rows of %d columns', file, numel(cells), ...
          numel(lines) - 1, numel(header));
  end
  data = reshape(str2double(cells), numel(header), numel(lines) - 1)';
  bad = isnan(data) & !strcmpi(reshape(cells, numel(header), [])', 'nan');
  if any(bad(:))
    error('check_mat: %s: %d values are not numbers', file, nnz(bad));
  end
end

function check_columns(dir, m, header, data)
  fields = fieldnames(m.ts);
  if numel(fields) != numel(header) || numel(m.columns) != numel(header)
    error('check_mat: %s: ts has %d fields, columns %d names, the CSV %d columns', dir, ...
          numel(fields), numel(m.columns), numel(header));
  end
  for k = 1:numel(header)
    if !strcmp(m.columns{k}, header{k})
      error('check_mat: %s: columns{%d} is %s, the CSV header says %s', dir, k, ...
            m.columns{k}, header{k});
    end
    v = m.ts.(fields{k});
    if !isa(v, 'double') || !isequal(size(v), [rows(data), 1])
      error('check_mat: %s: ts.%s is %s %s, expected double %dx1', dir, fields{k}, ...
            class(v), mat2str(size(v)), rows(data));
    end
    if !isequaln(v, data(:, k))
      r = find(!(v == data(:, k) | (isnan(v) & isnan(data(:, k)))), 1);
      error('check_mat: %s: ts.%s differs from CSV column %s at row %d: %.17g vs %.17g', ...
            dir, fields{k}, header{k}, r, v(r), data(r, k));
    end
  end
end

function check_units(dir, m, header)
  schema = jsondecode(fileread(fullfile(dir, 'timeseries.schema.json')));
  cols = schema.columns;
  if numel(cols) != numel(header)
    error('check_mat: %s: the schema lists %d columns, the CSV has %d', dir, numel(cols), ...
          numel(header));
  end
  fields = fieldnames(m.ts);
  for k = 1:numel(cols)
    c = cols(k);
    if !strcmp(c.name, header{k}) || !strcmp(c.mat_field, fields{k})
      error('check_mat: %s: schema column %d is %s (%s), expected %s (%s)', dir, k, c.name, ...
            c.mat_field, header{k}, fields{k});
    end
    if !strcmp(m.units.(c.mat_field), c.unit) || isempty(c.unit)
      error('check_mat: %s: units.%s is "%s", the schema says "%s"', dir, c.mat_field, ...
            m.units.(c.mat_field), c.unit);
    end
    if !strcmp(m.descriptions.(c.mat_field), c.description)
      error('check_mat: %s: descriptions.%s differs from the schema', dir, c.mat_field);
    end
  end
end

function check_close(dir, what, got, want)
  if !(isnumeric(got) && isscalar(got) && abs(double(got) - want) <= 4 * eps(abs(want)))
    error('check_mat: %s: %s is %s in run.mat, %.17g in summary.json', dir, what, ...
          num2str(got, 17), want);
  end
end

function check_summary(dir, m, kind)
  j = jsondecode(fileread(fullfile(dir, 'summary.json')));
  s = m.summary;
  agents = fieldnames(j.agents);
  for k = 1:numel(agents)
    a = agents{k};
    for f = {'mean', 'max', 'median'}
      check_close(dir, ['summary.agents.' a '.error.' f{1}], s.agents.(a).error.(f{1}), ...
                  j.agents.(a).error_m.(f{1}));
    end
    check_close(dir, ['summary.agents.' a '.error.final'], s.agents.(a).error.final, ...
                j.agents.(a).final_error_m);
  end
  links = fieldnames(j.links);
  for k = 1:numel(links)
    l = links{k};
    check_close(dir, ['summary.links.' l '.loss_rate'], s.links.(l).loss_rate, ...
                j.links.(l).loss_rate);
  end
  check_close(dir, 'summary.run.wall_s', s.run.wall_s, j.run.wall_s);
  check_close(dir, 'summary.run.simulated_s', s.run.simulated_s, j.run.simulated_s);
  check_close(dir, 'summary.run.control_steps', s.run.control_steps, j.run.control_steps);
  if !strcmp(m.scenario.name, j.scenario.name) || !strcmp(m.scenario.kind, kind) ...
     || !strcmp(j.kind, kind) || !isa(m.scenario.seed, 'uint64') ...
     || m.scenario.seed != j.scenario.seed
    error('check_mat: %s: scenario %s (%s, seed %d) in run.mat, %s (%s, seed %d) expected', ...
          dir, m.scenario.name, m.scenario.kind, m.scenario.seed, j.scenario.name, kind, ...
          j.scenario.seed);
  end
end
