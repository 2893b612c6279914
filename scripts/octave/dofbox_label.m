function text = dofbox_label(run, name, quantity)
% DOFBOX_LABEL  Axis label with unit for column NAME of a run from DOFBOX_LOAD:
%   dofbox_label(run, 'time_s')              -> 'time [s]'
%   dofbox_label(run, 'velocity_rad_per_s')  -> 'velocity [rad/s]'
%   dofbox_label(run, 'position_rad', 'output angle') -> 'output angle [rad]'
% A dimensionless column is labelled '[-]'.
  if ~isfield(run.units, name)
    error('dofbox_label: no unit known for column ''%s''', name);
  end
  unit = run.units.(name);
  if nargin < 3
    quantity = name;
    suffix = ['_' unit];
    if ~isempty(unit) && numel(name) > numel(suffix) && strcmp(name(end-numel(suffix)+1:end), suffix)
      quantity = name(1:end-numel(suffix));
    end
    quantity = strrep(quantity, '_', ' ');
  end
  if isempty(unit)
    shown = '-';
  else
    shown = strrep(strrep(unit, '_per_', '/'), '_', ' ');
  end
  text = sprintf('%s [%s]', quantity, shown);
end
