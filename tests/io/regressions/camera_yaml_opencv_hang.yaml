%YAML:1. i=x8
   r/ r: 3
.5
-- 