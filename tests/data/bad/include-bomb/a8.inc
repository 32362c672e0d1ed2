$ end
