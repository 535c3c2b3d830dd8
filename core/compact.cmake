# compact sources
